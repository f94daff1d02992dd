#pragma once
// The contact sheet: one row per input, one column per sampled time, labels on the left and time
// codes on top, as the FacEMOTE paper's Color Plate 2 shows variants of one expression.
#include <cairo.h>

#include <string>
#include <vector>

#include "preview/face_draw.h"
#include "preview/face_model.h"
#include "preview/preview_rows.h"

namespace facemote::preview {

// Pixel geometry of a sheet. Cells are cell x cell, separated by kGap.
struct SheetLayout {
  static constexpr int kLabelWidth = 200;
  static constexpr int kHeader = 30;
  static constexpr int kGap = 6;
  int cell = 0, rows = 0, columns = 0, width = 0, height = 0;
  CellTransform cellAt(const FaceModel& face, int row, int column) const;
};

// Throws InputError when the sheet would be larger than 16384 pixels a side or 64 megapixels,
// or has no rows or columns.
SheetLayout sheetLayout(int rows, int columns, int cell);

// Draws the whole sheet.
void drawSheet(cairo_t* cr, const SheetLayout& layout, const FaceModel& face,
               const std::vector<PreviewRow>& rows, const std::vector<double>& times);

// Writes the sheet to `path` (.png or .svg) atomically. Throws InputError for another extension.
void writeSheet(const std::string& path, const FaceModel& face, const std::vector<PreviewRow>& rows,
                const std::vector<double>& times, int cell);

}  // namespace facemote::preview

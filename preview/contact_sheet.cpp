#include "preview/contact_sheet.h"

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "plot/cairo_output.h"

namespace facemote::preview {
namespace {

constexpr int kMaxSide = 16384;
constexpr long long kMaxPixels = 64LL << 20;

void drawRowLabel(cairo_t* cr, const SheetLayout& layout, const PreviewRow& row, double top) {
  const double left = SheetLayout::kGap, width = SheetLayout::kLabelWidth - 2 * SheetLayout::kGap;
  const double lineHeight = 18;
  const double textHeight = lineHeight * (1 + row.detail.size());
  double y = top + (layout.cell - textHeight) / 2;
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  setFont(cr, 13, true);
  drawText(cr, fitText(cr, row.label, width), left, y + lineHeight / 2, 0.0, 0.5);
  setFont(cr, 12, false);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  for (const std::string& line : row.detail) {
    y += lineHeight;
    drawText(cr, fitText(cr, line, width), left, y + lineHeight / 2, 0.0, 0.5);
  }
}

}  // namespace

CellTransform SheetLayout::cellAt(const FaceModel& face, int row, int column) const {
  return fitCell(face, kLabelWidth + column * (cell + kGap), kHeader + row * (cell + kGap), cell);
}

SheetLayout sheetLayout(int rows, int columns, int cell) {
  if (rows < 1 || columns < 1) throw InputError("preview: a contact sheet needs rows and columns");
  SheetLayout l{cell, rows, columns};
  const long long width =
      SheetLayout::kLabelWidth + static_cast<long long>(columns) * (cell + SheetLayout::kGap);
  const long long height =
      SheetLayout::kHeader + static_cast<long long>(rows) * (cell + SheetLayout::kGap);
  if (width > kMaxSide || height > kMaxSide || width * height > kMaxPixels) {
    throw InputError("preview: a sheet of " + std::to_string(rows) + " rows x " +
                     std::to_string(columns) + " columns of " + std::to_string(cell) +
                     " px would be " + std::to_string(width) + " x " + std::to_string(height) +
                     " px; at most 16384 a side and 64 megapixels: use a smaller --size or "
                     "fewer rows or columns");
  }
  l.width = static_cast<int>(width);
  l.height = static_cast<int>(height);
  return l;
}

void drawSheet(cairo_t* cr, const SheetLayout& layout, const FaceModel& face,
               const std::vector<PreviewRow>& rows, const std::vector<double>& times) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  setFont(cr, 13, false);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  for (int c = 0; c < layout.columns; ++c) {
    const CellTransform cell = layout.cellAt(face, 0, c);
    drawText(cr, secondsText(times[c]), cell.left + cell.size / 2, SheetLayout::kHeader / 2.0, 0.5,
             0.5);
  }
  for (int r = 0; r < layout.rows; ++r) {
    drawRowLabel(cr, layout, rows[r], layout.cellAt(face, r, 0).top);
    for (int c = 0; c < layout.columns; ++c) {
      const Clip& clip = rows[r].clip;
      const FacePose pose = poseFace(face, fapValuesAt(clip, frameAt(clip, times[c])));
      drawFace(cr, face, pose, layout.cellAt(face, r, c));
    }
  }
}

void writeSheet(const std::string& path, const FaceModel& face, const std::vector<PreviewRow>& rows,
                const std::vector<double>& times, int cell) {
  const std::string ext = lowerExtension(path);
  if (ext != ".png" && ext != ".svg") {
    throw InputError(path, 0, "unknown sheet format '" + ext + "'; use .png or .svg");
  }
  checkRows(rows);
  const SheetLayout layout =
      sheetLayout(static_cast<int>(rows.size()), static_cast<int>(times.size()), cell);
  const PageFormat format = ext == ".png" ? PageFormat::kPng : PageFormat::kSvg;
  writeFileAtomic(path, renderPage(format, layout.width, layout.height, path,
                                   [&](cairo_t* cr) { drawSheet(cr, layout, face, rows, times); }));
}

}  // namespace facemote::preview

#include "cli/fap_sink.h"

#include <filesystem>
#include <utility>

#include "cli/sweep_manifest.h"
#include "core_cpu/dataset_dir.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/output_guard.h"

namespace facemote::cli {
namespace fs = std::filesystem;

namespace {
constexpr const char* kProvenanceJson = "provenance.json";
}  // namespace

Directory createOutputDirectories(const std::string& dir, std::span<const std::string> clipDirs) {
  try {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw IoError(dir, "cannot create the directory", ec.value());
    Directory root = Directory::open(dir);
    for (const std::string& sub : clipDirs) root.sub(sub, true);
    return root;
  } catch (const IoError& e) {
    if (e.diskFull()) throw;
    throw InputError(std::string("cannot create the output directories: ") + e.what());
  }
}

void checkFapOutputs(const std::string& dir, std::span<const std::string> inputs,
                     std::span<const std::string> clipDirs) {
  checkOutputDirectory(dir, inputs, clipDirs);
  checkOutputFilesIn(dir, std::vector<std::string>{kProvenanceJson});
}

std::string fapManifestLine(const JobPlan& plan, const OutputNamer& name,
                            const std::string& backend, std::size_t job, const std::string& hash) {
  const Job& spec = plan.jobs[job];
  return manifestLine({job, plan.paths[spec.clip], spec.effort, name(job), hash,
                       plan.clips[spec.clip].frames, backend});
}

FapManifestSink::FapManifestSink(const std::string& dir, const JobPlan& plan, OutputNamer name,
                                 std::string backend, const nlohmann::ordered_json& description,
                                 const std::string& manifest, bool append)
    : plan_(plan),
      formatter_(plan.dialect),
      name_(std::move(name)),
      backend_(std::move(backend)),
      root_(createOutputDirectories(dir, plan.clipNames)),
      manifestName_(manifest),
      manifest_(append && existsAt(root_, manifest) ? AppendFile::openExisting(root_, manifest)
                                                    : AppendFile::create(root_, manifest)),
      batch_(root_) {
  nlohmann::ordered_json header{{"schema", "facemote-provenance"}, {"schema_version", 1}};
  header.update(description);
  header["jobs"] = plan.jobs.size();
  batch_.add(kProvenanceJson,
             header.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  batch_.commit();
}

void FapManifestSink::write(std::size_t job, const Clip& out) {
  const std::string relative = name_(job);
  const std::string text = formatter_.format(out, plan_.paths[plan_.jobs[job].clip]);
  std::string line = fapManifestLine(plan_, name_, backend_, job, contentHash(text));
  manifest_.reserve(line.size());  // the line will fit, however full the disk gets
  batch_.add(relative, text);
  waiting_.push_back({std::move(line), job});
  if (waiting_.size() >= kBatch) flush();
}

void FapManifestSink::flush() {
  const std::vector<Waiting> landing = std::exchange(waiting_, {});
  try {
    batch_.commit();
  } catch (const std::exception& e) {
    try {
      list(std::span(landing).first(batch_.landed()));
    } catch (const IoError& listing) {
      throw listing.after(e);
    }
    throw;
  }
  list(landing);
}

std::string FapManifestSink::keptWhere() const {
  return "listed in " + root_.pathOf(manifestName_);
}

// Appends the lines of the outputs the batch just put in place, in one write; if that fails,
// the manifest is as before and those outputs are removed.
void FapManifestSink::list(std::span<const Waiting> entries) {
  std::string lines;
  for (const Waiting& entry : entries) lines += entry.line;
  try {
    manifest_.append(lines);
  } catch (const IoError&) {
    batch_.removeLanded();
    throw;
  }
  for (const Waiting& entry : entries) samples_ += jobSamples(plan_, entry.job);
  finished_ += entries.size();
}

}  // namespace facemote::cli

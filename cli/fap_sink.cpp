#include "cli/fap_sink.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <optional>
#include <thread>
#include <utility>

#include "cli/sweep_manifest.h"
#include "core_cpu/dataset_dir.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/output_guard.h"

namespace facemote::cli {
namespace fs = std::filesystem;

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
  checkOutputFilesIn(dir, std::vector<std::string>{std::string(kProvenanceFile)});
}

std::string fapManifestLine(const JobPlan& plan, const OutputNamer& name,
                            const std::string& backend, std::size_t job, const std::string& hash) {
  const Job& spec = plan.jobs[job];
  return manifestLine({job, plan.paths[spec.clip], spec.effort, name(job), hash,
                       plan.clips[spec.clip].frames, backend});
}

unsigned defaultOutputThreads() {
  return std::max(1u, std::thread::hardware_concurrency());
}

FapManifestSink::FapManifestSink(const std::string& dir, const JobPlan& plan, OutputNamer name,
                                 std::string backend, const nlohmann::ordered_json& description,
                                 const std::string& manifest, bool append, unsigned threads,
                                 bool widened)
    : plan_(plan),
      formatter_(plan.dialect),
      widened_(widened),
      name_(std::move(name)),
      backend_(std::move(backend)),
      root_(createOutputDirectories(dir, plan.clipNames)),
      manifestName_(manifest),
      manifest_(append && existsAt(root_, manifest) ? AppendFile::openExisting(root_, manifest)
                                                    : AppendFile::create(root_, manifest)),
      batches_{AtomicBatch(root_), AtomicBatch(root_)},
      landInBackground_(threads > 1),
      capacity_(4 * std::max(threads, 1u)),
      workers_(threads > 1 ? threads : 0) {
  nlohmann::ordered_json header{{"schema", "facemote-provenance"}, {"schema_version", 1}};
  header.update(description);
  header["jobs"] = plan.jobs.size();
  filling().add(std::string(kProvenanceFile),
                header.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  filling().commit();
}

// On a worker: the text, its hash and manifest line, the temporary.
FapManifestSink::Written FapManifestSink::writeTemporary(std::size_t job,
                                                         std::vector<float> values) {
  const std::uint32_t clip = plan_.jobs[job].clip;
  const std::string text =
      formatter_.formatOutput(plan_.clips[clip], values, widened_, plan_.paths[clip]);
  std::string line = fapManifestLine(plan_, name_, backend_, job, contentHash(text));
  return {batches_[0].write(name_(job), text), {std::move(line), job}, std::move(values)};
}

void FapManifestSink::write(std::size_t job, const Clip& out) {
  try {
    while (workers_.outstanding() >= capacity_ ||
           (workers_.outstanding() > 0 && framesInFlight_ >= kFramesInFlight)) {
      land(std::move(*workers_.take()));
    }
    framesInFlight_ += out.frames;
    std::vector<float> values;
    if (!spare_.empty()) {
      values = std::move(spare_.back());
      spare_.pop_back();
    }
    values.assign(out.values.begin(), out.values.end());
    workers_.submit([this, job, values = std::move(values)]() mutable {
      return writeTemporary(job, std::move(values));
    });
    while (std::optional<Written> ready = workers_.takeReady()) land(std::move(*ready));
  } catch (...) {
    dropOutstanding();  // they come after the failure
    awaitLanding();     // a failure of the batch before comes first, as in a one-thread run
    throw;
  }
}

void FapManifestSink::land(Written written) {
  framesInFlight_ -= plan_.clips[plan_.jobs[written.entry.job].clip].frames;
  {
    const std::lock_guard lock(manifestMutex_);
    manifest_.reserve(written.entry.line.size());  // the line will fit, however full the disk gets
  }
  filling().add(std::move(written.file));
  waiting_.push_back(std::move(written.entry));
  if (spare_.size() < capacity_) spare_.push_back(std::move(written.values));
  if (waiting_.size() >= kBatch) flush();
}

void FapManifestSink::landOutstanding() {
  try {
    while (std::optional<Written> next = workers_.take()) land(std::move(*next));
  } catch (...) {
    dropOutstanding();
    throw;
  }
}

void FapManifestSink::dropOutstanding() noexcept {
  while (workers_.outstanding() > 0) {
    try {
      workers_.take();  // waits for it; its temporary goes with it
    } catch (...) {
    }
  }
  framesInFlight_ = 0;
}

void FapManifestSink::complete() {
  landOutstanding();
  flush();
  awaitLanding();
}

// The outputs handed over before a failure still land, up to a worker's own failure.
void FapManifestSink::keepFinished() {
  std::exception_ptr failure;
  try {
    landOutstanding();
  } catch (...) {
    failure = std::current_exception();
  }
  flush();
  awaitLanding();
  if (failure) std::rethrow_exception(failure);
}

void FapManifestSink::flush() {
  awaitLanding();
  AtomicBatch& batch = filling();
  filling_ = 1 - filling_;
  std::vector<Waiting> entries = std::exchange(waiting_, {});
  auto landing = [this, &batch, entries = std::move(entries)] { return landBatch(batch, entries); };
  // std::launch::deferred: landed inside awaitLanding() below, on this thread.
  landing_ = std::async(landInBackground_ ? std::launch::async : std::launch::deferred,
                        std::move(landing));
  if (!landInBackground_) awaitLanding();
}

FapManifestSink::Landed FapManifestSink::landBatch(AtomicBatch& batch,
                                                   std::span<const Waiting> entries) {
  Landed landed;
  try {
    try {
      batch.commit();
    } catch (const std::exception& e) {
      try {
        landed.samples = list(batch, entries.first(batch.landed()));
        landed.listed = batch.landed();
      } catch (const IoError& listing) {
        throw listing.after(e);
      }
      throw;
    }
    landed.samples = list(batch, entries);
    landed.listed = entries.size();
  } catch (...) {
    landed.failure = std::current_exception();
  }
  return landed;
}

void FapManifestSink::awaitLanding() {
  if (!landing_.valid()) return;
  const Landed landed = landing_.get();
  finished_ += landed.listed;
  samples_ += landed.samples;
  if (landed.failure) {  // what came after the batch is dropped, as if it had failed in place
    filling().discard();
    waiting_.clear();
    std::rethrow_exception(landed.failure);
  }
}

std::string FapManifestSink::keptWhere() const {
  return "listed in " + root_.pathOf(manifestName_);
}

// Appends the lines of the outputs the batch just put in place, in one write, and returns their
// samples; if that fails, the manifest is as before and those outputs are removed.
double FapManifestSink::list(AtomicBatch& batch, std::span<const Waiting> entries) {
  std::string lines;
  for (const Waiting& entry : entries) lines += entry.line;
  try {
    const std::lock_guard lock(manifestMutex_);
    manifest_.append(lines);
  } catch (const IoError&) {
    batch.removeLanded();
    throw;
  }
  double samples = 0;
  for (const Waiting& entry : entries) samples += jobSamples(plan_, entry.job);
  return samples;
}

}  // namespace facemote::cli

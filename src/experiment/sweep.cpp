#include "rftaxis/experiment/sweep.hpp"

#include <fcntl.h>
#include <openssl/evp.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>
#include <thread>

#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/field_survey.hpp"

namespace rftaxis::experiment {
namespace {

constexpr const char* kJournalMagic = "rftaxis-sweep-journal 1";
constexpr std::size_t kLineHashHex = 16;

[[noreturn]] void fail_errno(const std::string& what, const std::filesystem::path& file) {
  throw Error(what + " " + file.string() + ": " + std::strerror(errno));
}

void write_all(int fd, const std::string& bytes, const std::filesystem::path& file) {
  std::size_t at = 0;
  while (at < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + at, bytes.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail_errno("cannot write", file);
    at += static_cast<std::size_t>(n);
  }
}

void sync_dir(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

// Fields of an encoded episode, in order; termination (free text) is the rest of the line.
struct Fields {
  std::vector<std::string_view> items;
  std::string_view rest;
};
Fields split(std::string_view text, std::size_t count) {
  Fields f;
  std::size_t at = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t space = text.find(' ', at);
    if (space == std::string_view::npos) throw Error("episode line: expected " + std::to_string(count + 1) + " fields");
    f.items.push_back(text.substr(at, space - at));
    at = space + 1;
  }
  f.rest = text.substr(at);
  return f;
}
template <class T>
T parse_as(std::string_view s) {
  T v{};
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw Error("episode line: bad field '" + std::string(s) + "'");
  return v;
}

// A file written beside, synced and renamed into place: it appears whole or not at all.
void write_atomically(const std::filesystem::path& file, const std::string& bytes) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) fail_errno("cannot create", tmp);
  write_all(fd, bytes, tmp);
  if (::fsync(fd) != 0) fail_errno("cannot sync", tmp);
  ::close(fd);
  std::filesystem::rename(tmp, file);
  sync_dir(file.parent_path());
}

std::string identity_file_text(const std::vector<SweepIdentityItem>& items) {
  std::string text;
  for (const auto& item : items) text += item.name + "\t" + item.value + "\n";
  return text;
}

// What differs between the items an output folder recorded (identity.txt) and this sweep's: "NAME
// (VALUE then, VALUE now)" for each name both have, joined by "; " (empty: none found).
std::string changed_items(const std::filesystem::path& recorded, const std::vector<SweepIdentityItem>& now) {
  std::ifstream in(recorded, std::ios::binary);
  std::string line, out;
  while (std::getline(in, line)) {
    const std::size_t tab = line.rfind('\t');
    if (tab == std::string::npos) continue;
    const std::string name = line.substr(0, tab), then = line.substr(tab + 1);
    for (const auto& item : now)
      if (item.name == name && item.value != then)
        out += (out.empty() ? "" : "; ") + name + " (" + then + " then, " + item.value + " now)";
  }
  return out;
}

}  // namespace

std::string sha256_hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1) throw Error("sha256 failed");
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out.push_back(kHex[digest[i] >> 4]);
    out.push_back(kHex[digest[i] & 15]);
  }
  return out;
}

std::string encode_episode(const EpisodeResult& r) {
  std::ostringstream o;
  const auto d = [&](double v) { o << round_trip(v) << ' '; };
  const auto i = [&](auto v) { o << v << ' '; };
  i(r.index), i(r.seed), i(int{r.success}), d(r.final_error_m), d(r.estimate_error_m), d(r.path_length_m),
      d(r.straight_m);
  d(r.geodesic_m), i(r.contacts), i(r.wall_crossings), d(r.success_radius_m), d(r.reach_path_m), i(r.packets),
      d(r.time_s);
  i(r.iterations), i(r.holds), i(int{r.arrived}), d(r.uncertainty_m), i(r.rejected_peaks), d(r.noise_sigma_db);
  d(r.sweep_noise_sigma_db), i(int{r.ascent_reaches}), d(r.ascent_reach_path_m), i(int{r.gain_fallback});
  o << r.termination;
  return o.str();
}

EpisodeResult decode_episode(const std::string& text) {
  const Fields f = split(text, 24);
  std::size_t k = 0;
  const auto d = [&] { return parse_as<double>(f.items[k++]); };
  const auto l = [&] { return parse_as<long>(f.items[k++]); };
  const auto u = [&] { return parse_as<std::uint64_t>(f.items[k++]); };
  const auto b = [&] {
    const int v = parse_as<int>(f.items[k++]);
    if (v != 0 && v != 1) throw Error("episode line: bad flag");
    return v == 1;
  };
  EpisodeResult r;
  r.index = u(), r.seed = u(), r.success = b(), r.final_error_m = d(), r.estimate_error_m = d(), r.path_length_m = d();
  r.straight_m = d(), r.geodesic_m = d(), r.contacts = l(), r.wall_crossings = l(), r.success_radius_m = d();
  r.reach_path_m = d(), r.packets = l(), r.time_s = d(), r.iterations = static_cast<int>(l()),
  r.holds = static_cast<int>(l());
  r.arrived = b(), r.uncertainty_m = d(), r.rejected_peaks = static_cast<int>(l()), r.noise_sigma_db = d();
  r.sweep_noise_sigma_db = d(), r.ascent_reaches = b(), r.ascent_reach_path_m = d(), r.gain_fallback = b();
  r.termination = std::string(f.rest);
  return r;
}

// ---- journal ----

SweepJournal::SweepJournal(const std::filesystem::path& dir, const std::string& spec_hash, std::uint64_t units,
                           const std::vector<SweepIdentityItem>& items)
    : file_(dir / "journal.txt"), offsets_(units, 0) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create " + dir.string() + ": " + ec.message());
  const std::string header = std::string(kJournalMagic) + " " + spec_hash + " " + std::to_string(units) + "\n";
  const std::filesystem::path identity_file = dir / "identity.txt";
  if (!std::filesystem::exists(file_)) {
    // The items first, then the header, each atomically: a journal always has its items beside it.
    write_atomically(identity_file, identity_file_text(items));
    write_atomically(file_, header);
  }
  // One writer per output folder: a second sweep on it (or a rank orphaned by a killed mpirun)
  // would interleave its lines with ours.
  fd_ = ::open(file_.c_str(), O_RDWR | O_CLOEXEC);  // no child (gnuplot) inherits the lock
  if (fd_ < 0) fail_errno("cannot open", file_);
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
    throw ConfigError(file_.string(), 0, "<output>",
                      "in use by another sweep that is still running (the journal is locked); wait for it or stop it");
  std::ifstream in(file_, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line + "\n" != header) {
    const bool ours = line.rfind(kJournalMagic, 0) == 0;
    // Issue 26: say which input file (or the build) changed, where the folder recorded them.
    const std::string changed = ours ? changed_items(identity_file, items) : "";
    ::close(fd_);  // and its lock: the destructor does not run for a constructor that throws
    fd_ = -1;
    throw ConfigError(
        file_.string(), 1, "<output>",
        !ours ? "not a sweep journal; use another --out"
        : !changed.empty()
            ? "this output folder holds the results of a different sweep: changed since it began: " + changed +
                  "; use another --out, or delete the folder to start over"
            : "this output folder holds the results of a different sweep (spec or base scenario changed: journal " +
                  line.substr(std::strlen(kJournalMagic)) + ", this spec " + spec_hash + " " + std::to_string(units) +
                  "); use another --out, or delete the folder to start over");
  }
  std::uint64_t at = header.size();
  while (std::getline(in, line)) {
    const bool complete = !in.eof();
    bool ok = complete && line.size() > kLineHashHex + 1 && line[kLineHashHex] == ' ';
    if (ok) {
      const std::string body = line.substr(kLineHashHex + 1);
      ok = sha256_hex(body).compare(0, kLineHashHex, line, 0, kLineHashHex) == 0;
      if (ok) {
        try {
          const std::size_t space = body.find(' ');
          const auto unit = parse_as<std::uint64_t>(std::string_view(body).substr(0, space));
          (void)decode_episode(body.substr(space + 1));
          ok = unit < units;
          if (ok && offsets_[unit] == 0) {
            offsets_[unit] = at + 1;
            ++done_;
          }
        } catch (const Error&) {
          ok = false;
        }
      }
    }
    if (!ok) break;  // torn (no newline) or corrupt: cut here, redo from here
    at += line.size() + 1;
  }
  in.close();
  const auto size = static_cast<std::uint64_t>(std::filesystem::file_size(file_));
  if (size > at) {
    discarded_ = size - at;
    if (::ftruncate(fd_, static_cast<off_t>(at)) != 0 || ::fsync(fd_) != 0) fail_errno("cannot truncate", file_);
  }
  size_ = at;
  if (::lseek(fd_, static_cast<off_t>(at), SEEK_SET) < 0) fail_errno("cannot seek", file_);
}

SweepJournal::~SweepJournal() {
  if (fd_ >= 0) ::close(fd_);
}

bool SweepJournal::done(std::uint64_t unit) const {
  std::lock_guard lock(mutex_);
  return offsets_.at(unit) != 0;
}

std::uint64_t SweepJournal::done_count() const {
  std::lock_guard lock(mutex_);
  return done_;
}

void SweepJournal::append(std::uint64_t unit, const EpisodeResult& result) {
  const std::string body = std::to_string(unit) + " " + encode_episode(result);
  const std::string line = sha256_hex(body).substr(0, kLineHashHex) + " " + body + "\n";
  std::lock_guard lock(mutex_);
  if (offsets_.at(unit) != 0) return;
  write_all(fd_, line, file_);
  if (::fdatasync(fd_) != 0) fail_errno("cannot sync", file_);
  offsets_[unit] = size_ + 1;
  size_ += line.size();
  ++done_;
}

void SweepJournal::for_each(const std::function<void(std::uint64_t, const EpisodeResult&)>& f) const {
  std::ifstream in(file_, std::ios::binary);
  std::string line;
  for (std::uint64_t u = 0; u < offsets_.size(); ++u) {
    if (offsets_[u] == 0) throw Error(file_.string() + ": unit " + std::to_string(u) + " has not run");
    in.seekg(static_cast<std::streamoff>(offsets_[u] - 1));
    if (!std::getline(in, line)) throw Error("cannot read " + file_.string());
    const std::string body = line.substr(kLineHashHex + 1);
    f(u, decode_episode(body.substr(body.find(' ') + 1)));
  }
}

// ---- local source ----

LocalWorkSource::LocalWorkSource(SweepJournal& journal, std::function<void(std::uint64_t)> on_done)
    : journal_(journal), on_done_(std::move(on_done)) {}

std::optional<std::uint64_t> LocalWorkSource::next() {
  std::lock_guard lock(mutex_);
  while (next_ < journal_.units() && journal_.done(next_)) ++next_;
  if (next_ >= journal_.units()) return std::nullopt;
  return next_++;
}

void LocalWorkSource::complete(std::uint64_t unit, const EpisodeResult& result) {
  journal_.append(unit, result);
  if (on_done_) on_done_(unit);
}

// ---- engine ----

SweepEngine::SweepEngine(SweepSpec spec) : spec_(std::move(spec)), points_(new Point[spec_.point_count()]) {}

const SweepEngine::Point& SweepEngine::point(std::size_t p) const {
  Point& pt = points_[p];
  std::call_once(pt.once, [&] {
    pt.scenario = spec_.point_scenario(p);
    pt.floor = make_floor(pt.scenario);
  });
  return pt;
}

EpisodeResult SweepEngine::run_unit(std::uint64_t unit) const {
  const Point& pt = point(static_cast<std::size_t>(unit / spec_.runs));
  return run_scenario_episode(pt.scenario, spec_.seed, unit % spec_.runs, nullptr, pt.floor.get());
}

void SweepEngine::run(SweepWorkSource& source, int threads) const {
  if (threads < 1) throw Error("threads: must be >= 1");
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    try {
      while (!stop) {
        const auto unit = source.next();
        if (!unit) return;
        source.complete(*unit, run_unit(*unit));
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
  };
  {
    std::vector<std::jthread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace rftaxis::experiment

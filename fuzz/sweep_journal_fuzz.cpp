// libFuzzer target: the sweep journal (DIR/journal.txt, what `rftaxis sweep` resumes from) and its
// episode lines. Build and run: scripts/fuzz.sh [SECONDS|Nx] sweep_journal_fuzz. Seeds: the found
// corpus tests/data/fuzz/sweep_journal_fuzz (journal lines written by the library itself).
// Each input is read three ways:
//  1. as one episode line, through experiment::decode_episode: a line that decodes encodes to a
//     line that decodes to the same line again (the round trip of encode_episode);
//  2. as a journal file as it is on disk (header, then "HASH UNIT EPISODE" lines): opened with
//     SweepJournal for 4 units, the torn or corrupt tail is cut, and every unit it says is done reads
//     back through for_each;
//  3. as the bodies of journal lines, "UNIT EPISODE" a line, each signed with its true line hash
//     (the fuzzer cannot forge SHA-256, and without this the parser behind the hash would be reached
//     only by the seeds), then as 2.
// Checks beyond ASan/UBSan/LSan: the only exception is rftaxis::Error, done_count() <= units, and a
// journal whose units are all done reads back every one.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/sweep.hpp"

namespace {
void require(bool condition) {
  if (!condition) std::abort();
}
constexpr const char* kHeader = "rftaxis-sweep-journal 1 fuzz 4\n";  // spec hash "fuzz", 4 units
constexpr std::uint64_t kUnits = 4;
std::filesystem::path dir;  // removed at exit

void open_journal(const std::string& bytes) {
  {
    std::ofstream out(dir / "journal.txt", std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  try {
    rftaxis::experiment::SweepJournal journal(dir, "fuzz", kUnits);
    require(journal.done_count() <= kUnits);
    require(journal.discarded_bytes() <= bytes.size());
    if (journal.done_count() == kUnits) {
      std::uint64_t seen = 0;
      journal.for_each([&](std::uint64_t unit, const rftaxis::experiment::EpisodeResult&) { require(unit == seen++); });
      require(seen == kUnits);
    }
  } catch (const rftaxis::Error&) {
  }
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  dir = std::filesystem::temp_directory_path() / ("rftaxis_sweep_journal_fuzz." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto episode = rftaxis::experiment::decode_episode(text);
    const std::string line = rftaxis::experiment::encode_episode(episode);
    require(rftaxis::experiment::encode_episode(rftaxis::experiment::decode_episode(line)) == line);
  } catch (const rftaxis::Error&) {
  }
  open_journal(text);
  std::string signed_lines = kHeader;
  std::string_view rest(text);
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    const std::string body(rest.substr(0, nl));
    signed_lines += rftaxis::experiment::sha256_hex(body).substr(0, 16) + " " + body;
    if (nl == std::string_view::npos) break;  // a last line without newline: torn
    signed_lines += '\n';
    rest.remove_prefix(nl + 1);
  }
  open_journal(signed_lines);
  return 0;
}

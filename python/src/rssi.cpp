// rftaxis.read_rssi: the per-frame table of `rftaxis rssi --pcap FILE [--ta MAC] --csv`, as
// columns (docs/io.md). The file is read with the GIL released.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include "bindings.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/io/capture_reader.hpp"

namespace rftaxis::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

py::dict frame_columns(const std::vector<io::RssiFrame>& f) {
  using io::RssiFrame;
  auto mac = [](const std::optional<io::MacAddress>& a) { return a ? a->to_string() : std::string(); };
  py::dict d;
  d["frame"] = column<std::uint64_t>(f, [](const RssiFrame& r) { return r.number; });
  d["time_s"] = column<double>(f, [](const RssiFrame& r) { return r.time_s; });
  std::vector<std::string> ta, sa;
  for (const auto& r : f) ta.push_back(mac(r.ta)), sa.push_back(mac(r.sa));
  d["ta"] = string_column(ta);
  d["sa"] = string_column(sa);
  d["signal_dbm"] = column<double>(f, [](const RssiFrame& r) { return r.signal_dbm.value_or(kNaN); });
  d["noise_dbm"] = column<double>(f, [](const RssiFrame& r) { return r.noise_dbm.value_or(kNaN); });
  py::list antennas;
  for (const auto& r : f) {
    py::list chains;
    for (const auto& a : r.antennas)
      chains.append(
          py::make_tuple(a.antenna ? py::object(py::int_(*a.antenna)) : py::object(py::none()), a.signal_dbm));
    antennas.append(chains);
  }
  d["antenna_signals_dbm"] = py::module_::import("numpy").attr("array")(antennas, py::arg("dtype") = "O");
  d["frequency_mhz"] = column<double>(f, [](const RssiFrame& r) { return r.frequency_mhz.value_or(kNaN); });
  d["rate_mbps"] = column<double>(f, [](const RssiFrame& r) { return r.rate_mbps.value_or(kNaN); });
  d["bad_fcs"] = column<bool>(f, [](const RssiFrame& r) { return r.bad_fcs; });
  return d;
}

}  // namespace

void bind_rssi(py::module_& m) {
  m.def(
      "_read_rssi",
      [](const std::filesystem::path& pcap, std::optional<std::string> ta, bool keep_bad_fcs, bool all) {
        io::ReadOptions options;
        options.keep_bad_fcs = keep_bad_fcs;
        if (ta) {
          options.transmitter = io::MacAddress::parse(*ta);
          if (!options.transmitter)
            throw ConfigError("read_rssi", 0, "ta", "not a MAC address (aa:bb:cc:dd:ee:ff): '" + *ta + "'");
        }
        std::vector<io::RssiFrame> frames;
        {
          py::gil_scoped_release release;
          io::CaptureReader reader = io::CaptureReader::open_file(pcap, options);
          while (auto frame = reader.next())
            if (frame->signal_dbm || all) frames.push_back(std::move(*frame));  // as `rftaxis rssi` [--all]
        }
        return frame_columns(frames);
      },
      py::arg("pcap"), py::arg("ta") = py::none(), py::arg("keep_bad_fcs") = false, py::arg("all") = false,
      "Per-frame columns of a radiotap capture; use rftaxis.read_rssi.");
}

}  // namespace rftaxis::python

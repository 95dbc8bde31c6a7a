// `rftaxis beacon`: UDP packets at a fixed rate, for a receiver to measure RSSI on.
// Payload and pacing: include/rftaxis/io/beacon.hpp; see docs/io.md.
#include <pthread.h>

#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <stop_token>
#include <string>
#include <thread>

#include "commands.hpp"
#include "rftaxis/io/beacon.hpp"

namespace rftaxis::cli {
namespace {

struct BeaconArgs {
  std::string to;
  double rate_hz = 30.0;
  std::uint64_t count = 0;
  double duration_s = 0.0;
  std::size_t size_bytes = 32;
};

int run_beacon(const BeaconArgs& a) {
  io::BeaconOptions o;
  o.to = io::parse_endpoint(a.to);
  o.rate_hz = a.rate_hz;
  if (a.count > 0) o.count = a.count;
  if (a.duration_s != 0.0) o.duration_s = a.duration_s;
  o.size_bytes = a.size_bytes;
  io::UdpBeacon beacon(o);
  // Ctrl-C or SIGTERM ends the run cleanly, with its summary: the signals are blocked here and
  // taken by a watcher thread (sigtimedwait), which asks the beacon to stop.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigset_t previous;
  pthread_sigmask(SIG_BLOCK, &signals, &previous);
  std::stop_source stop;
  io::BeaconSummary s;
  {
    std::jthread watcher([&](std::stop_token self) {
      const timespec tick{0, 100'000'000};
      while (!self.stop_requested())
        if (sigtimedwait(&signals, nullptr, &tick) > 0) {
          stop.request_stop();
          return;
        }
    });
    s = beacon.run(stop.get_token());
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  char line[200];
  std::snprintf(line, sizeof line,
                "sent %llu packets to %s in %.3f s (%.2f Hz), %llu send errors, max lateness %.3f ms\n",
                static_cast<unsigned long long>(s.packets_sent), a.to.c_str(), s.elapsed_s,
                s.achieved_rate_hz(), static_cast<unsigned long long>(s.send_errors),
                1e3 * s.max_lateness_s);
  std::cout << line;
  if (stop.stop_requested()) std::cerr << "beacon: stopped by signal\n";
  return s.packets_sent > 0 || s.send_errors == 0 ? 0 : 1;
}

}  // namespace

void add_beacon_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BeaconArgs>();
  auto* sub = app.add_subcommand("beacon", "Send UDP packets at a fixed rate (sequence + timestamp)");
  sub->add_option("--to", args->to, "destination HOST:PORT (or [IPV6]:PORT)")->required();
  sub->add_option("--rate", args->rate_hz, "packets per second")->capture_default_str();
  auto* count = sub->add_option("--count", args->count, "stop after N packets");
  auto* duration = sub->add_option("--duration", args->duration_s, "stop after S seconds");
  count->excludes(duration);
  sub->add_option("--size", args->size_bytes, "UDP payload bytes (20..1472)")->capture_default_str();
  sub->callback([args, &exit_code] { exit_code = run_beacon(*args); });
}

}  // namespace rftaxis::cli

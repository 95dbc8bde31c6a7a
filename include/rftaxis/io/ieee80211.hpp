#pragma once
// IEEE 802.11 MAC header (IEEE Std 802.11-2020 §9.2.3 general frame format, §9.2.4.1 Frame
// Control, §9.3 per-type formats): frame type, the four address fields and what they mean.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "rftaxis/io/mac_address.hpp"

namespace rftaxis::io {

/// Frame Control Type subfield (§9.2.4.1.3, Table 9-1).
enum class FrameType : std::uint8_t { kManagement = 0, kControl = 1, kData = 2, kExtension = 3 };

/// Control frame subtypes (Table 9-1) that decide which addresses a control frame carries.
namespace control_subtype {
inline constexpr std::uint8_t kControlWrapper = 7;  ///< addr1 only, then a carried frame
inline constexpr std::uint8_t kCts = 12;            ///< addr1 (RA) only
inline constexpr std::uint8_t kAck = 13;            ///< addr1 (RA) only
}  // namespace control_subtype

enum class MacStatus : std::uint8_t {
  kOk,
  kTruncated,           ///< shorter than its type's header; addresses that fit are kept
  kUnsupportedVersion,  ///< protocol version != 0 (e.g. 802.11ah PV1): not parsed
};

std::string_view to_string(MacStatus status);

struct MacHeader {
  std::uint16_t frame_control = 0;  ///< as transmitted, little-endian decoded
  std::uint8_t type = 0;            ///< FrameType value, 0..3
  std::uint8_t subtype = 0;         ///< 0..15
  std::optional<MacAddress> addr1, addr2, addr3, addr4;
  /// Transmitter address (TA): addr2, for every frame that has one (not CTS, ACK, wrapper).
  std::optional<MacAddress> transmitter;
  /// Source address (SA) of a management or data frame, from To DS / From DS (Table 9-30):
  /// 00 -> addr2, 10 (To DS) -> addr2, 01 (From DS) -> addr3, 11 -> addr4.
  std::optional<MacAddress> source;

  bool to_ds() const { return (frame_control & 0x0100U) != 0; }
  bool from_ds() const { return (frame_control & 0x0200U) != 0; }
  /// type * 16 + subtype: Wireshark's wlan.fc.type_subtype for types 0..2.
  std::uint16_t type_subtype() const { return static_cast<std::uint16_t>(type << 4U | subtype); }
};

struct MacParseResult {
  MacStatus status = MacStatus::kTruncated;
  std::optional<MacHeader> header;  ///< absent only when the Frame Control field is cut off
};

/// Parses the MAC header at the start of `mpdu` (the 802.11 frame without its FCS).
/// Pure and total: never reads past the span.
MacParseResult parse_mac_header(std::span<const std::uint8_t> mpdu);

}  // namespace rftaxis::io

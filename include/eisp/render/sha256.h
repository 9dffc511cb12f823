// SHA-256 (FIPS 180-4) and base64 (RFC 4648), for the replay page's Content-Security-Policy,
// which names its inline script and style by the base64 of their SHA-256 digest.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace eisp::render {

std::array<std::uint8_t, 32> sha256(std::string_view bytes);
std::string base64(const std::uint8_t* bytes, std::size_t size);
// "sha256-<base64 digest>", a CSP hash source (CSP Level 3, "hash-source").
std::string csp_hash_source(std::string_view text);

}  // namespace eisp::render

#pragma once
// SHA-256 through OpenSSL's libcrypto (EVP interface).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace proofline {

using Sha256Digest = std::array<std::uint8_t, 32>;

/// Digest of a byte string.
Sha256Digest sha256(std::string_view bytes);
/// Digest of the concatenation prefix ‖ a ‖ b (the RFC 6962 node and leaf shapes).
Sha256Digest sha256(std::uint8_t prefix, std::string_view a, std::string_view b = {});

/// Lower-case hexadecimal, 64 characters.
std::string to_hex(const Sha256Digest& digest);
/// Parses 64 hexadecimal characters; returns false on anything else.
bool from_hex(std::string_view hex, Sha256Digest* digest);

/// Hex digest of a file's bytes. Throws InputError naming the file if it cannot be read.
std::string sha256_file_hex(const std::string& path);
/// Hex digest of a byte string.
std::string sha256_hex(std::string_view bytes);

}  // namespace proofline

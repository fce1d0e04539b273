// CRC-32/IEEE (the zlib, PNG and Ethernet CRC): reflected polynomial 0xEDB88320 (normal form
// 0x04C11DB7), initial value 0xFFFFFFFF, final XOR 0xFFFFFFFF. crc32("123456789") == 0xCBF43926,
// and it equals Python's zlib.crc32, so stream readers need no custom code.
#pragma once

#include <cstddef>
#include <cstdint>

namespace xfeat::stream {

// CRC of `n` bytes. To checksum in pieces, pass the previous result as `crc` (0 to start).
uint32_t crc32(const uint8_t* data, size_t n, uint32_t crc = 0);

}  // namespace xfeat::stream

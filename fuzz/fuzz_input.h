// Reading structured values off a fuzzer's input, for the targets that build
// mostly-valid messages from bytes. A small stand-in for clang's
// FuzzedDataProvider, which gcc builds (the replay tests) do not have. Past
// the end every read gives zeros / empty, so any input is a valid program.
#ifndef UAVTRACK_FUZZ_FUZZ_INPUT_H_
#define UAVTRACK_FUZZ_FUZZ_INPUT_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace uavtrack::fuzz {

class FuzzInput {
 public:
  FuzzInput(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  size_t remaining() const { return size_ - offset_; }

  uint8_t U8() { return static_cast<uint8_t>(Uint(1)); }
  uint16_t U16() { return static_cast<uint16_t>(Uint(2)); }
  uint32_t U32() { return static_cast<uint32_t>(Uint(4)); }
  uint64_t U64() { return Uint(8); }
  bool Bool() { return (U8() & 1) != 0; }

  // Raw IEEE bits: NaN, infinities and denormals included on purpose.
  float F32() {
    const uint32_t bits = U32();
    float value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }
  double F64() {
    const uint64_t bits = U64();
    double value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }

  // Up to n bytes (fewer at the end).
  std::string Bytes(size_t n) {
    n = std::min(n, remaining());
    std::string out(reinterpret_cast<const char*>(data_ + offset_), n);
    offset_ += n;
    return out;
  }
  std::string Rest() { return Bytes(remaining()); }

 private:
  // Little-endian, so that seeds written by hand read the same everywhere.
  uint64_t Uint(size_t bytes) {
    uint64_t value = 0;
    for (size_t i = 0; i < bytes && offset_ < size_; ++i) value |= uint64_t{data_[offset_++]} << (8 * i);
    return value;
  }

  const uint8_t* data_;
  size_t size_;
  size_t offset_ = 0;
};

}  // namespace uavtrack::fuzz

#endif  // UAVTRACK_FUZZ_FUZZ_INPUT_H_

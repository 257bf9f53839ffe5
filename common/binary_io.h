// Little helpers for the self-describing binary files of bundles (magic,
// little-endian u64 sizes, float/double arrays). Internal to screener_models.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace screener::binary_io {

class Writer {
 public:
  explicit Writer(std::string_view magic) : out_(magic) {}
  void U64(std::uint64_t v) { out_.append(reinterpret_cast<const char*>(&v), 8); }
  void F64(double v) { out_.append(reinterpret_cast<const char*>(&v), 8); }
  template <typename T>
  void Array(const std::vector<T>& v) {
    U64(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void Str(std::string_view s) {
    U64(s.size());
    out_.append(s);
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

// Reads what Writer wrote; every getter returns false (and stays false) once
// the data runs out or a size is implausible.
class Reader {
 public:
  Reader(std::string_view bytes, std::string_view magic) : bytes_(bytes) {
    ok_ = bytes.size() >= magic.size() && bytes.substr(0, magic.size()) == magic;
    pos_ = magic.size();
  }
  bool ok() const { return ok_; }
  bool at_end() const { return pos_ == bytes_.size(); }
  bool U64(std::uint64_t* v) { return Raw(v, 8); }
  bool F64(double* v) { return Raw(v, 8); }
  template <typename T>
  bool Array(std::vector<T>* v, std::uint64_t max_elems = (1ull << 28)) {
    std::uint64_t n = 0;
    if (!U64(&n) || n > max_elems || n * sizeof(T) > bytes_.size() - pos_) return ok_ = false;
    v->resize(n);
    return Raw(v->data(), n * sizeof(T));
  }
  bool Str(std::string* s) {
    std::uint64_t n = 0;
    if (!U64(&n) || n > bytes_.size() - pos_) return ok_ = false;
    s->assign(bytes_.substr(pos_, n));
    pos_ += n;
    return true;
  }

 private:
  bool Raw(void* dst, std::size_t n) {
    if (!ok_ || bytes_.size() - pos_ < n) return ok_ = false;
    // An empty vector's data() may be null, and memcpy(nullptr, ..., 0) is
    // undefined (found by tests/fuzz/binary_readers_fuzzer.cpp).
    if (n > 0) std::memcpy(dst, bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
  bool ok_ = false;
};

}  // namespace screener::binary_io

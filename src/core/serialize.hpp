// A plain binary archive for checkpoints: values and vectors of trivially
// copyable types, written as their bytes with sizes, read back in the same
// order. Bit-exact, so a resumed run continues with exactly the state it
// stopped with.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace rockdem {

class ArchiveWriter {
 public:
  // An archive held in bytes().
  ArchiveWriter() = default;
  // An archive handed to `sink` as it is made, in pieces (a vector's bytes
  // straight from the vector, small values gathered first), and held by no
  // one: a checkpoint goes to its file so. flush() hands the last values.
  explicit ArchiveWriter(std::function<void(std::string_view)> sink) : sink_(std::move(sink)) {}
  // An archive of which only size() is kept: what it would take.
  static ArchiveWriter counting() {
    ArchiveWriter w;
    w.count_only_ = true;
    return w;
  }
  std::size_t size() const { return size_; }  // bytes put so far
  void flush() {
    if (!sink_) return;
    if (!bytes_.empty()) sink_(bytes_);
    bytes_.clear();
  }

  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(static_cast<std::uint64_t>(v.size()));
    append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    append(s.data(), s.size());
  }
  void put(const std::vector<std::string>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const std::string& s : v) put(s);
  }
  void put(const std::vector<bool>&) = delete;  // not contiguous
  // Bytes as they are, without their length: an archive made elsewhere.
  void put_bytes(std::string_view bytes) { append(bytes.data(), bytes.size()); }
  // field(): put() under the name ArchiveReader gives get(), so that one
  // list of fields can serve both directions.
  template <class T>
  void field(const T& v) {
    put(v);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void append(const char* p, std::size_t n) {
    size_ += n;
    if (count_only_) return;
    if (sink_ && n >= kGathered) {
      flush();
      sink_(std::string_view(p, n));
      return;
    }
    bytes_.append(p, n);
    if (sink_ && bytes_.size() >= kGathered) flush();
  }

  static constexpr std::size_t kGathered = 1 << 16;  // a sink's pieces, at least
  std::function<void(std::string_view)> sink_;
  std::string bytes_;
  std::size_t size_ = 0;
  bool count_only_ = false;
};

// Reads bytes it does not own (a checkpoint's state is the run's whole
// model: a copy would double a resumed run's memory); they must outlive it.
class ArchiveReader {
 public:
  explicit ArchiveReader(std::string_view bytes) : bytes_(bytes) {}
  explicit ArchiveReader(std::string&&) = delete;  // a temporary would not outlive it

  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
  }
  template <class T>
  void get(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::uint64_t n = 0;
    get(n);
    need(n * sizeof(T));
    v.resize(n);
    std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  void get(std::string& s) {
    std::uint64_t n = 0;
    get(n);
    need(n);
    s.assign(bytes_.data() + at_, n);
    at_ += n;
  }
  void get(std::vector<std::string>& v) {
    std::uint64_t n = 0;
    get(n);
    need(n * sizeof(std::uint64_t));  // each a size at least
    v.resize(n);
    for (std::string& s : v) get(s);
  }
  template <class T>
  void field(T& v) {
    get(v);
  }
  template <class T>
  T get() {
    T v{};
    get(v);
    return v;
  }
  bool done() const { return at_ == bytes_.size(); }
  std::size_t position() const { return at_; }  // bytes read so far

 private:
  void need(std::size_t n) const {
    if (n > bytes_.size() - at_) throw Error("checkpoint is truncated or damaged");
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
};

}  // namespace rockdem

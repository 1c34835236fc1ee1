#pragma once
// Helpers for the generated C structs' sequences and strings.
//
// Writing: point a sequence at memory the caller keeps alive until write()
// returns (dds_write serialises before returning, CYCLONEDDS.md), with
// _release = false so nothing tries to free it. Reading: view a received
// sequence as a span, valid only while the sample (or its loan) lives.

#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace farsight::bus {

// The element type of a generated sequence struct.
template <typename Seq>
using SequenceElement = std::remove_pointer_t<decltype(Seq::_buffer)>;

template <typename Seq>
std::span<const SequenceElement<Seq>> view(const Seq& seq) {
  if (seq._buffer == nullptr) return {};
  return {seq._buffer, seq._length};
}

// Borrows `data` for the sequence; `data` must outlive the write.
template <typename Seq, typename T>
void borrow(Seq& seq, const T* data, std::size_t count) {
  using Element = SequenceElement<Seq>;
  static_assert(sizeof(Element) == sizeof(T), "sequence element and data differ in size");
  // The C struct holds a non-const pointer; the bus only reads through it.
  seq._buffer = reinterpret_cast<Element*>(const_cast<T*>(data));
  seq._length = static_cast<std::uint32_t>(count);
  seq._maximum = static_cast<std::uint32_t>(count);
  seq._release = false;
}

template <typename Seq, typename T>
void borrow(Seq& seq, const std::vector<T>& data) {
  borrow(seq, data.data(), data.size());
}

// Borrows a string field; `text` must outlive the write.
inline char* borrow(const std::string& text) { return const_cast<char*>(text.c_str()); }

// A received string field (may be null in a zero-initialised struct).
inline std::string_view view(const char* text) { return text == nullptr ? std::string_view() : text; }

}  // namespace farsight::bus

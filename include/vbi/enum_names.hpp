#pragma once
// One name table per enum: the name each value has in case files, summary.json and history
// columns, written once beside the enum. The case readers parse with it, the writers print
// with it, so a name can never be spelt two ways.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vbi {

template <class E>
struct EnumName {
  E value;
  std::string_view name;  ///< a literal: data() is null-terminated
};

template <class E, std::size_t N>
using EnumNames = std::array<EnumName<E>, N>;

/// The name of `value`; "?" for a value the table does not list.
template <class E, std::size_t N>
[[nodiscard]] constexpr std::string_view name_of(const EnumNames<E, N>& table, E value) {
  for (const EnumName<E>& e : table) {
    if (e.value == value) return e.name;
  }
  return "?";
}

template <class E, std::size_t N>
[[nodiscard]] constexpr std::optional<E> value_of(const EnumNames<E, N>& table, std::string_view name) {
  for (const EnumName<E>& e : table) {
    if (e.name == name) return e.value;
  }
  return std::nullopt;
}

/// Every name, in table order (what an error message lists).
template <class E, std::size_t N>
[[nodiscard]] std::vector<std::string> names_of(const EnumNames<E, N>& table) {
  std::vector<std::string> out;
  out.reserve(N);
  for (const EnumName<E>& e : table) out.emplace_back(e.name);
  return out;
}

}  // namespace vbi

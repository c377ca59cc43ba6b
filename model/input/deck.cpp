#include "model/input/deck.h"

namespace tribofix::input {

std::string Index::to_string(std::size_t rank) const {
  if (rank == 0) return "";
  std::string text = "(";
  for (std::size_t d = 0; d < rank; ++d) {
    if (d) text += ",";
    text += std::to_string(at[d]);
  }
  return text + ")";
}

bool Deck::in_range(const Keyword& keyword, const Index& index) {
  for (std::size_t d = 0; d < 3; ++d) {
    if (d < keyword.dims.size()) {
      if (index.at[d] < keyword.dims[d].lower || index.at[d] > keyword.dims[d].upper) return false;
    } else if (index.at[d] != 0) {
      return false;
    }
  }
  return true;
}

std::size_t Deck::linear_position(const Keyword& keyword, const Index& index) {
  std::size_t position = 0;
  std::size_t stride = 1;
  for (std::size_t d = 0; d < keyword.dims.size(); ++d) {
    position += static_cast<std::size_t>(index.at[d] - keyword.dims[d].lower) * stride;
    stride *= static_cast<std::size_t>(keyword.dims[d].extent());
  }
  return position;
}

Index Deck::index_at(const Keyword& keyword, std::size_t position) {
  Index index;
  for (std::size_t d = 0; d < keyword.dims.size(); ++d) {
    const auto extent = static_cast<std::size_t>(keyword.dims[d].extent());
    index.at[d] = keyword.dims[d].lower + static_cast<int>(position % extent);
    position /= extent;
  }
  return index;
}

std::optional<SourceLocation> Deck::set(const Keyword& keyword, const Index& index, Value value,
                                        SourceLocation where) {
  auto [it, inserted] = entries_.try_emplace({keyword.name, index}, Entry{value, where});
  if (inserted) return std::nullopt;
  SourceLocation previous = it->second.where;
  it->second = Entry{std::move(value), std::move(where)};
  return previous;
}

const Keyword& Deck::keyword(std::string_view name, const Index& index) const {
  const Keyword* kw = registry_->find(name);
  if (!kw) throw DeckError("unknown keyword " + std::string(name));
  if (!in_range(*kw, index))
    throw DeckError(kw->name + index.to_string(3) + " is outside " + kw->shape_text());
  return *kw;
}

const Deck::Entry* Deck::find(std::string_view name, const Index& index) const {
  const auto it = entries_.find({to_upper(name), index});
  return it == entries_.end() ? nullptr : &it->second;
}

std::optional<Value> Deck::value(std::string_view name, const Index& index) const {
  const Keyword& kw = keyword(name, index);
  if (const Entry* e = find(kw.name, index)) return e->value;
  if (kw.defaults.empty()) return std::nullopt;
  if (kw.defaults.size() == 1) return kw.defaults.front();
  return kw.defaults.at(linear_position(kw, index));
}

namespace {
template <class T>
T typed(const Deck& deck, std::string_view name, const Index& index) {
  const std::optional<Value> v = deck.value(name, index);
  if (!v) throw DeckError(std::string(name) + " is UNDEFINED and has no default");
  if (const T* t = std::get_if<T>(&*v)) return *t;
  throw DeckError(std::string(name) + " is not of the requested type");
}
}  // namespace

double Deck::real(std::string_view name, const Index& index) const {
  return typed<double>(*this, name, index);
}
long Deck::integer(std::string_view name, const Index& index) const {
  return typed<long>(*this, name, index);
}
bool Deck::logical(std::string_view name, const Index& index) const {
  return typed<bool>(*this, name, index);
}
std::string Deck::string(std::string_view name, const Index& index) const {
  return typed<std::string>(*this, name, index);
}

std::optional<double> Deck::real_if_defined(std::string_view name, const Index& index) const {
  if (!defined(name, index)) return std::nullopt;
  return real(name, index);
}

SourceLocation Deck::where(std::string_view name, const Index& index) const {
  if (const Entry* e = find(name, index)) return e->where;
  return {};
}

}  // namespace tribofix::input

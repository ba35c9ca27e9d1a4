// Names across the sections of a scenario: each [[material]], [[wall]] and [[insertion]] has
// one, unique among its kind, and other sections refer to materials by name. Undefined and
// duplicate names are errors that list what is defined. Internal to sdfdem_scenario.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "solver/scenario/toml_section.h"

namespace sdfdem::scenario_toml {

/// The label of one element of an array of tables: "[[wall]] 'floor'", or "[[wall]] #2"
/// while it has no usable name.
std::string elementLabel(std::string_view kind, const toml::table& t, std::size_t index);

/// The names defined so far, with their lines, to reject duplicates.
class Names {
  public:
    explicit Names(std::string kind) : kind_(std::move(kind)) {}
    /// Records the name given at `key` of `s`; a name already defined is an error.
    void add(const Section& s, std::string_view key, const std::string& name);
    bool contains(const std::string& name) const { return lines_.count(name) > 0; }
    const std::vector<std::string>& list() const { return order_; }

  private:
    std::string kind_;
    std::map<std::string, int> lines_;
    std::vector<std::string> order_;
};

/// A reference to a [[material]] by name in node `n` (at `keyPath` of `s`); undefined names
/// list the defined ones.
std::string materialRef(const Section& s, const toml::node& n, std::string_view keyPath,
                        const Names& materials);
/// The same for the required key `key` of `s`.
std::string materialRef(const Section& s, std::string_view key, const Names& materials);

}  // namespace sdfdem::scenario_toml

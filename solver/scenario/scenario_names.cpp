// Names and material references across the scenario's sections (scenario_names.h).
#include "solver/scenario/scenario_names.h"

#include <fmt/format.h>

namespace sdfdem::scenario_toml {

std::string elementLabel(std::string_view kind, const toml::table& t, std::size_t index) {
    if (const auto* name = t.get_as<std::string>("name"); name && !name->get().empty()) {
        return fmt::format("[[{}]] '{}'", kind, name->get());
    }
    return fmt::format("[[{}]] #{}", kind, index + 1);
}

void Names::add(const Section& s, std::string_view key, const std::string& name) {
    const auto [it, inserted] = lines_.emplace(name, s.lineOfKey(key));
    if (!inserted) {
        s.fail(key, fmt::format("duplicate {} name '{}' (first defined at line {}); names "
                                "must be unique",
                                kind_, name, it->second));
    }
    order_.push_back(name);
}

std::string materialRef(const Section& s, const toml::node& n, std::string_view keyPath,
                        const Names& materials) {
    const auto* str = n.as_string();
    if (!str) s.failAt(n, keyPath, fmt::format("expected a material name, got {}", describe(n)));
    const std::string& name = str->get();
    if (materials.contains(name)) return name;
    Keys defined(materials.list().begin(), materials.list().end());
    const auto suggestion = nearest(name, defined);
    s.failAt(n, keyPath,
             fmt::format("undefined material '{}'{}; defined materials: {}", name,
                         suggestion ? fmt::format(" (did you mean '{}'?)", *suggestion) : "",
                         quotedList(defined, "'", "and")));
}

std::string materialRef(const Section& s, std::string_view key, const Names& materials) {
    if (!s.has(key)) s.missing(key);
    return materialRef(s, *s.get(key), s.path(key), materials);
}

}  // namespace sdfdem::scenario_toml

// The scenario file (TOML) → plain Scenario data. docs/scenario.md documents every key.
//
// Why so strict: a DEM run takes hours, and a misspelt key that quietly falls back to its
// default wastes them. So unknown keys, wrong types, missing keys, out-of-range values and
// dangling material names all stop the program before it starts, naming the file, the line and
// the key, and the nearest valid key or value when one is close.
//
// This file is the outline: the TOML syntax, the top-level sections, and the order in which
// the sections are read (materials before what refers to them). How one table is checked is
// toml_section.h; what each section holds is in the *_sections.cpp files.
#include "solver/scenario/scenario.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.h"
#include "solver/scenario/coarse_grain.h"
#include "solver/scenario/die_fill_section.h"
#include "solver/scenario/insertion_sections.h"
#include "solver/scenario/material_sections.h"
#include "solver/scenario/scenario_names.h"
#include "solver/scenario/simulation_sections.h"
#include "solver/scenario/toml_section.h"
#include "solver/scenario/wall_sections.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;
using scenario_toml::describe;
using scenario_toml::kDocsHint;
using scenario_toml::Keys;
using scenario_toml::lineOf;
using scenario_toml::Names;
using scenario_toml::nearest;
using scenario_toml::SourceFile;
// The section readers.
using scenario_toml::readContact;
using scenario_toml::readDieFill;
using scenario_toml::readDomain;
using scenario_toml::readInsertions;
using scenario_toml::readMaterials;
using scenario_toml::readOutput;
using scenario_toml::readPairs;
using scenario_toml::readSimulation;
using scenario_toml::readWalls;

// ---- the top level ----------------------------------------------------------------------------

const Keys kTables = {"simulation", "domain", "contact", "output", "die_fill"};
const Keys kArrays = {"material", "pair", "wall", "insertion"};

std::string headerOf(std::string_view name) {
    const bool isArray = std::find(kArrays.begin(), kArrays.end(), name) != kArrays.end();
    return fmt::format(isArray ? "[[{}]]" : "[{}]", name);
}

/// Top-level keys are sections: report unknown ones as sections, with the header to write.
void checkTopLevel(const SourceFile& file, const toml::table& root) {
    Keys all = kTables;
    all.insert(all.end(), kArrays.begin(), kArrays.end());
    for (const auto& [key, node] : root) {
        const std::string_view name = key.str();
        const int line = lineOf(node);
        if (std::find(all.begin(), all.end(), name) == all.end()) {
            const auto suggestion = nearest(name, all);
            const std::string what = node.is_table()             ? fmt::format("[{}]", name)
                                     : node.is_array_of_tables() ? fmt::format("[[{}]]", name)
                                                                 : fmt::format("key '{}'", name);
            file.fail(
                line, {}, {},
                fmt::format(
                    "unknown section {}{}", what,
                    suggestion ? fmt::format("; did you mean {}?", headerOf(*suggestion)) : ""),
                "sections: [simulation], [domain], [contact], [[material]], [[pair]], "
                "[[wall]], [[insertion]], [output], [die_fill]");
        }
        const bool isArray = std::find(kArrays.begin(), kArrays.end(), name) != kArrays.end();
        if (isArray && !node.is_array_of_tables()) {
            file.fail(line, {}, {},
                      fmt::format("{} must be an array of tables: write [[{}]], once per {}, got "
                                  "{}",
                                  name, name, name, describe(node)));
        }
        if (!isArray && !node.is_table()) {
            file.fail(
                line, {}, {},
                fmt::format("{} must be a table: write [{}], got {}", name, name, describe(node)));
        }
    }
}

const toml::table& requiredTable(const SourceFile& file, const toml::table& root,
                                 std::string_view name) {
    const auto* t = root.get_as<toml::table>(name);
    if (!t) {
        throw UsageError(fmt::format("{}: missing required section [{}]", file.name, name),
                         kDocsHint);
    }
    return *t;
}

toml::table parseToml(const std::string& text, const SourceFile& f) {
    try {
        return toml::parse(std::string_view(text), std::string_view(f.name));
    } catch (const toml::parse_error& e) {
        throw UsageError(fmt::format("{}:{}: TOML syntax error: {}", f.name, e.source().begin.line,
                                     e.description()),
                         "see https://toml.io for the syntax; docs/scenario.md for the keys");
    }
}

}  // namespace

Scenario parseScenario(const std::string& text, const std::filesystem::path& file) {
    const SourceFile f{file.string(), file.parent_path()};
    const toml::table root = parseToml(text, f);
    checkTopLevel(f, root);

    Scenario s;
    s.file = file;
    s.text = text;
    s.simulation = readSimulation(f, requiredTable(f, root, "simulation"), file);
    s.domain = readDomain(f, requiredTable(f, root, "domain"));
    s.contact = readContact(f, requiredTable(f, root, "contact"));
    Names materials("material");
    s.materials = readMaterials(f, root, materials);
    s.pairs = readPairs(f, root, materials);
    s.walls = readWalls(f, root, materials);
    s.insertions = readInsertions(f, root, materials, s.materials);
    checkCoarseGrain(s);
    if (const auto* output = root.get_as<toml::table>("output")) {
        s.output = readOutput(f, *output);
    }
    if (const auto* dieFill = root.get_as<toml::table>("die_fill")) {
        s.dieFill = readDieFill(f, *dieFill, s.walls);
    }
    return s;
}

Scenario loadScenarioFile(const std::filesystem::path& file) {
    std::error_code ec;
    const auto status = fs::status(file, ec);
    if (!fs::exists(status)) {
        throw UsageError(fmt::format("{}: no such file", file.string()),
                         "give the path of a scenario .toml file (docs/scenario.md)");
    }
    if (fs::is_directory(status)) {
        throw UsageError(fmt::format("{}: is a directory, not a scenario file", file.string()),
                         "give the path of a scenario .toml file (docs/scenario.md)");
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        throw UsageError(fmt::format("{}: cannot open: {}", file.string(), std::strerror(errno)),
                         "check the file's permissions");
    }
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) {
        throw UsageError(fmt::format("{}: cannot read: {}", file.string(), std::strerror(errno)));
    }
    return parseScenario(text.str(), file);
}

}  // namespace sdfdem

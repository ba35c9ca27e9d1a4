// [contact], [[material]] and [[pair]] (material_sections.h; docs/scenario.md for the keys).
#include "solver/scenario/material_sections.h"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem::scenario_toml {
namespace {

MaterialSpec readMaterial(const Section& s, Names& names) {
    MaterialSpec m;
    m.name = s.requiredString("name");
    names.add(s, "name", m.name);
    m.density = s.requiredNumber("density", Range::Density);
    m.restitution = s.number("restitution", m.restitution, Range::Restitution);
    m.friction = s.number("friction", m.friction, Range::NonNegative);
    m.rollingFriction = s.number("rolling_friction", m.rollingFriction, Range::NonNegative);
    m.youngsModulus = s.number("youngs_modulus", m.youngsModulus, Range::Positive);
    m.poissonRatio = s.number("poisson_ratio", m.poissonRatio, Range::PoissonRatio);
    m.coarseGrain = s.number("coarse_grain", m.coarseGrain, Range::Positive);
    if (m.coarseGrain < 1.0)
        s.fail("coarse_grain",
               fmt::format("must be >= 1 (each parcel stands for λ³ particles of the powder), "
                           "got {}",
                           formatNumber(m.coarseGrain)),
               "give 1 for the powder itself, or a larger ratio for parcels");
    m.where = s.where();
    if (s.has("coarse_grain")) m.whereCoarseGrain = s.whereKey("coarse_grain");
    return m;
}

const std::vector<std::pair<std::string_view, ContactModel>> kModels = {
    {"linear", ContactModel::Linear}, {"hertz", ContactModel::Hertz}};
const std::vector<std::pair<std::string_view, CohesionModel>> kCohesions = {
    {"none", CohesionModel::None}, {"sjkr", CohesionModel::Sjkr}, {"jkr", CohesionModel::Jkr}};

/// "[[pair]] ['steel', 'glass']" when the materials can be read, else "[[pair]] #2".
std::string pairLabel(const toml::table& t, std::size_t index) {
    std::string label = fmt::format("[[pair]] #{}", index + 1);
    if (const auto* m = t.get_as<toml::array>("materials");
        m && m->size() == 2 && (*m)[0].is_string() && (*m)[1].is_string()) {
        label = fmt::format("[[pair]] ['{}', '{}']", (*m)[0].as_string()->get(),
                            (*m)[1].as_string()->get());
    }
    return label;
}

/// The pairs given so far (in name order) and the line of each.
using PairsSeen = std::map<std::pair<std::string, std::string>, int>;

PairSpec readPair(const Section& s, const Names& materials, PairsSeen& seen) {
    PairSpec p;
    const toml::array* names = s.array("materials", "an array of two material names");
    if (!names) s.missing("materials");
    if (names->size() != 2) {
        s.fail("materials", fmt::format("expected two material names, got {}", names->size()));
    }
    p.materialA = materialRef(s, (*names)[0], s.path("materials[0]"), materials);
    p.materialB = materialRef(s, (*names)[1], s.path("materials[1]"), materials);
    const auto key = std::minmax(p.materialA, p.materialB);
    const auto [it, inserted] = seen.emplace(key, s.lineOfKey("materials"));
    if (!inserted) {
        s.fail("materials", fmt::format("the pair '{}'/'{}' is already given at line {}", key.first,
                                        key.second, it->second));
    }
    p.restitution = s.number("restitution", Range::Restitution);
    p.friction = s.number("friction", Range::NonNegative);
    p.rollingFriction = s.number("rolling_friction", Range::NonNegative);
    p.model = s.choice<ContactModel>("model", kModels);
    p.cohesion = s.choice<CohesionModel>("cohesion", kCohesions);
    p.cohesionEnergyDensity = s.number("cohesion_energy_density", Range::Positive);
    p.workOfAdhesion = s.number("work_of_adhesion", Range::Positive);
    // A key the pair's own cohesion does not use is refused here; one the cohesion it takes
    // from [contact] does not use, by the contact table.
    if (p.cohesion) {
        const auto refuse = [&](const char* name, const char* model, const char* fix) {
            s.fail(name, fmt::format("this pair has cohesion = \"{}\"", model), fix);
        };
        if (*p.cohesion != CohesionModel::Sjkr && p.cohesionEnergyDensity)
            refuse("cohesion_energy_density", *p.cohesion == CohesionModel::Jkr ? "jkr" : "none",
                   "remove the key, or set cohesion = \"sjkr\"");
        if (*p.cohesion != CohesionModel::Jkr && p.workOfAdhesion)
            refuse("work_of_adhesion", *p.cohesion == CohesionModel::Sjkr ? "sjkr" : "none",
                   "remove the key, or set cohesion = \"jkr\"");
    }
    p.limitForce = s.boolean("limit_force");
    p.where = s.where();
    return p;
}

}  // namespace

ContactSpec readContact(const SourceFile& f, const toml::table& t) {
    const Section s(f, t, "[contact]", "",
                    {"model", "normal_stiffness", "tangential_stiffness", "damping",
                     "normal_damping", "tangential_damping", "impact_speed", "cohesion",
                     "cohesion_energy_density", "work_of_adhesion", "limit_force"});
    ContactSpec c;
    const auto model = s.choice<ContactModel>("model", kModels);
    c.model = model.value_or(ContactModel::Linear);
    c.whereModel = model ? s.whereKey("model") : s.where();
    const bool hertz = c.model == ContactModel::Hertz;
    s.rejectKeysNotFor("model", hertz ? "hertz" : "linear", model.has_value(),
                       {{"impact_speed", {"hertz"}}});
    // A Hertz scenario needs k_n only for the [[pair]]s that choose the linear law
    // (checkContactModels says so at the pair).
    c.normalStiffness = hertz ? s.number("normal_stiffness", 0.0, Range::Positive)
                              : s.requiredNumber("normal_stiffness", Range::Positive);
    c.tangentialStiffness = s.number("tangential_stiffness", -1.0, Range::Positive);
    c.impactSpeed = s.number("impact_speed", -1.0, Range::Positive);
    const auto absolute = s.choice<bool>("damping", {{"restitution", false}, {"absolute", true}});
    c.absoluteDamping = absolute.value_or(false);
    if (hertz && c.absoluteDamping)
        s.fail("damping", "the Hertz law takes its damping from the restitution",
               "remove damping = \"absolute\" (and normal_damping), or use model = \"linear\"");
    s.rejectKeysNotFor("damping", c.absoluteDamping ? "absolute" : "restitution",
                       absolute.has_value(),
                       {{"normal_damping", {"absolute"}}, {"tangential_damping", {"absolute"}}});
    if (c.absoluteDamping) {
        c.normalDamping =
            s.requiredNumber("normal_damping", Range::NonNegative, "damping = \"absolute\"");
        c.tangentialDamping = s.number("tangential_damping", c.normalDamping, Range::NonNegative);
    }
    const auto cohesion = s.choice<CohesionModel>("cohesion", kCohesions);
    c.cohesion = cohesion.value_or(CohesionModel::None);
    const bool sjkr = c.cohesion == CohesionModel::Sjkr, jkr = c.cohesion == CohesionModel::Jkr;
    if (jkr && !hertz)
        s.fail("cohesion", "JKR adhesion acts on Hertz contacts: it needs model = \"hertz\"",
               "add model = \"hertz\" (with each material's youngs_modulus), or use "
               "cohesion = \"sjkr\"");
    s.rejectKeysNotFor("cohesion",
                       sjkr  ? "sjkr"
                       : jkr ? "jkr"
                             : "none",
                       cohesion.has_value(),
                       {{"cohesion_energy_density", {"sjkr"}}, {"work_of_adhesion", {"jkr"}}});
    if (sjkr)
        c.cohesionEnergyDensity =
            s.requiredNumber("cohesion_energy_density", Range::Positive, "cohesion = \"sjkr\"");
    if (jkr)
        c.workOfAdhesion =
            s.requiredNumber("work_of_adhesion", Range::Positive, "cohesion = \"jkr\"");
    c.limitForce = s.boolean("limit_force").value_or(false);
    c.where = s.where();
    return c;
}

std::vector<MaterialSpec> readMaterials(const SourceFile& f, const toml::table& root,
                                        Names& names) {
    std::vector<MaterialSpec> materials;
    forEachElement(root, "material", [&](const toml::table& t, std::size_t i) {
        materials.push_back(
            readMaterial(Section(f, t, elementLabel("material", t, i), "",
                                 {"name", "density", "restitution", "friction", "rolling_friction",
                                  "youngs_modulus", "poisson_ratio", "coarse_grain"}),
                         names));
    });
    if (materials.empty()) {
        throw UsageError(fmt::format("{}: no [[material]] section: define at least one", f.name),
                         kDocsHint);
    }
    return materials;
}

std::vector<PairSpec> readPairs(const SourceFile& f, const toml::table& root,
                                const Names& materials) {
    std::vector<PairSpec> pairs;
    PairsSeen seen;
    forEachElement(root, "pair", [&](const toml::table& t, std::size_t i) {
        pairs.push_back(readPair(
            Section(f, t, pairLabel(t, i), "",
                    {"materials", "restitution", "friction", "rolling_friction", "model",
                     "cohesion", "cohesion_energy_density", "work_of_adhesion", "limit_force"}),
            materials, seen));
    });
    return pairs;
}

}  // namespace sdfdem::scenario_toml

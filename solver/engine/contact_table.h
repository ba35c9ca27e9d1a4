// Contact parameters per pair of materials, from the scenario's [contact], [[material]] and
// [[pair]] sections: a dense table indexed by (material a, material b), symmetric.
// Particle and wall materials share one list, so a [[pair]] can override glass–steel.
#pragma once

#include <string>
#include <vector>

#include "solver/engine/contact_law.h"
#include "solver/scenario/scenario.h"

namespace sdfdem {

class ContactTable {
  public:
    ContactTable() = default;
    explicit ContactTable(const Scenario& scenario);

    const PairLaw& law(std::uint32_t a, std::uint32_t b) const { return laws_[a * count_ + b]; }
    std::uint32_t materialCount() const { return count_; }
    /// The dense table, law(a, b) = laws()[a · materialCount() + b], for the force loops.
    const PairLaw* laws() const { return laws_.data(); }
    /// Index of a material by name; throws UsageError naming `where` when it is not defined.
    std::uint32_t materialIndex(const std::string& name, const std::string& where) const;
    const std::vector<std::string>& names() const { return names_; }

  private:
    std::uint32_t count_ = 0;
    std::vector<std::string> names_;
    std::vector<PairLaw> laws_;
};

}  // namespace sdfdem

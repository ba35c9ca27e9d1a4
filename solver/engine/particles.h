// The particles of a run as struct-of-arrays (Box2D v3 style): one contiguous array per field,
// indexed by a particle's current slot. Slots change when particles are reordered
// (spatial_order.h) or removed; `id` is the particle's identity for its whole life (outputs,
// history, restart).
//
// Hot state — what the force and integration loops touch every step — is position, velocity,
// angular velocity, force, torque, radius and the inverse mass/inertia. Cold state (id,
// material) is read only by the contact table lookup and the outputs.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "solver/engine/vec3.h"

namespace sdfdem {

struct Particles {
    // hot
    std::vector<Vec3> position;         ///< m
    std::vector<Vec3> velocity;         ///< m/s
    std::vector<Vec3> angularVelocity;  ///< rad/s
    std::vector<Vec3> force;            ///< N, total this step (gravity included)
    std::vector<Vec3> torque;           ///< N m
    std::vector<double> radius;         ///< m
    std::vector<double> mass;           ///< kg
    std::vector<double> invMass;        ///< 1/kg
    std::vector<double> invInertia;     ///< 1/(kg m²), solid sphere I = 2/5 m r²
    // cold
    std::vector<std::uint64_t> id;
    std::vector<std::uint32_t> material;

    std::size_t size() const { return position.size(); }

    /// Appends one sphere at rest of the given material density.
    void add(std::uint64_t particleId, const Vec3& x, const Vec3& v, const Vec3& w, double r,
             double density, std::uint32_t materialIndex);

    /// Reorders every array so that new slot k holds old slot order[k].
    void permute(const std::vector<std::uint32_t>& order);

    /// Keeps the slots whose keep[k] is true, in their order.
    void compact(const std::vector<char>& keep);

    /// ½ m v² + ½ I ω² summed in slot order.
    double kineticEnergy() const;
};

/// Mass of a solid sphere of radius r and density ρ: m = 4/3 π r³ ρ.
double sphereMass(double radius, double density);

}  // namespace sdfdem

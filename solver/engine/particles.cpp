#include "solver/engine/particles.h"

#include <cmath>

#include "core/error.h"

namespace sdfdem {

double sphereMass(double radius, double density) {
    return 4.0 / 3.0 * M_PI * radius * radius * radius * density;
}

void Particles::add(std::uint64_t particleId, const Vec3& x, const Vec3& v, const Vec3& w, double r,
                    double density, std::uint32_t materialIndex) {
    const double m = sphereMass(r, density);
    position.push_back(x);
    velocity.push_back(v);
    angularVelocity.push_back(w);
    force.push_back(Vec3::Zero());
    torque.push_back(Vec3::Zero());
    radius.push_back(r);
    mass.push_back(m);
    invMass.push_back(1.0 / m);
    invInertia.push_back(1.0 / (0.4 * m * r * r));
    id.push_back(particleId);
    material.push_back(materialIndex);
}

namespace {

template <typename T>
void permuteArray(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
    std::vector<T> out(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
    a.swap(out);
}

template <typename T>
void compactArray(std::vector<T>& a, const std::vector<char>& keep) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (keep[k]) a[n++] = a[k];
    a.resize(n);
}

}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order) {
    SDFDEM_ASSERT(order.size() == size(), "a permutation covers every particle");
    permuteArray(position, order);
    permuteArray(velocity, order);
    permuteArray(angularVelocity, order);
    permuteArray(force, order);
    permuteArray(torque, order);
    permuteArray(radius, order);
    permuteArray(mass, order);
    permuteArray(invMass, order);
    permuteArray(invInertia, order);
    permuteArray(id, order);
    permuteArray(material, order);
}

void Particles::compact(const std::vector<char>& keep) {
    SDFDEM_ASSERT(keep.size() == size(), "one flag per particle");
    compactArray(position, keep);
    compactArray(velocity, keep);
    compactArray(angularVelocity, keep);
    compactArray(force, keep);
    compactArray(torque, keep);
    compactArray(radius, keep);
    compactArray(mass, keep);
    compactArray(invMass, keep);
    compactArray(invInertia, keep);
    compactArray(id, keep);
    compactArray(material, keep);
}

double Particles::kineticEnergy() const {
    double e = 0.0;
    for (std::size_t k = 0; k < size(); ++k) {
        const double inertia = 1.0 / invInertia[k];
        e += 0.5 * mass[k] * velocity[k].squaredNorm() +
             0.5 * inertia * angularVelocity[k].squaredNorm();
    }
    return e;
}

}  // namespace sdfdem

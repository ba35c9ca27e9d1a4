// The contact dataset of a snapshot ([output] contacts = true): every touching contact of the
// step's force evaluation, with its force and overlap, in the snapshot's group /contacts, and
// as two more grids of snapshots.xdmf for ParaView: the pairs as line cells between the two
// particle centres (a force-chain picture: Tube, coloured by normal_force), the wall contacts
// as points where they touch. docs/output.md has the layout.
//
// Example:
//   SnapshotContacts c;
//   c.pairRows = {0, 1};  c.pairForce = {0.1, 0, 0};  c.pairNormal = {1, 0, 0};
//   c.pairOverlap = {1e-6};
//   frame.contacts = c;  // SnapshotWriter::write() calls writeSnapshotContacts()
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sdfdem {

class Hdf5File;

struct SnapshotContacts {
    std::vector<std::uint32_t> pairRows;   ///< 2 per pair: rows i, j of the particle arrays
    std::vector<double> pairForce;         ///< 3 per pair, N: on i by j
    std::vector<double> pairNormal;        ///< 3 per pair: unit, from j to i
    std::vector<double> pairOverlap;       ///< per pair, m (negative: JKR past δ = 0)
    std::vector<std::uint32_t> wallRow;    ///< per wall contact: the particle's row
    std::vector<std::uint32_t> wallIndex;  ///< per wall contact: index into wallNames
    std::vector<double> wallForce;         ///< 3 per wall contact, N: on the particle
    std::vector<double> wallPoint;         ///< 3 per wall contact, m
    std::vector<double> wallNormal;        ///< 3 per wall contact: unit, out of the wall
    std::vector<double> wallOverlap;       ///< per wall contact, m
    std::vector<std::string> wallNames;    ///< every wall, in [[wall]] order

    std::size_t pairCount() const { return pairOverlap.size(); }
    std::size_t wallContactCount() const { return wallOverlap.size(); }
};

/// Writes /contacts/pairs and /contacts/walls into a snapshot file, with the particles' ids
/// (`ids`, one per row) beside the rows and the normal and tangential parts of each force.
/// The vectors' lengths must agree (asserted).
void writeSnapshotContacts(Hdf5File& f, const SnapshotContacts& c,
                           const std::vector<std::uint64_t>& ids);

/// The two XDMF grids of a snapshot's contacts (none for a kind with no contact: ParaView's
/// readers reject empty grids). `file` is the snapshot's path relative to the index, escaped
/// for XML; `particles` the snapshot's particle count (the pairs' lines join its points).
std::string xdmfContactGrids(const std::string& file, std::uint64_t particles, std::uint64_t pairs,
                             std::uint64_t wallContacts);

}  // namespace sdfdem

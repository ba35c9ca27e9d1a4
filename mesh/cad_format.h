// Which industrial CAD exchange format a file holds, judged by its content first and its
// extension second, without OpenCASCADE (so that a build without it can still say "this is
// STEP, and this build cannot read it").
//
// - STEP (ISO 10303-21): the file begins with "ISO-10303-21;". An IFC file has the same syntax
//   but the IFC schema (FILE_SCHEMA(('IFC...'))): it is left to assimp, which reads IFC.
// - IGES (fixed format): 80-column records whose column 73 names the section (S, G, D, P, T),
//   the first one of the Start or Global section.
// A file with a .step/.stp/.iges/.igs extension whose content is neither is reported as such
// (CadFormat::None with `extensionClaims` set), so that the caller can say so plainly instead of
// handing it to a mesh reader.
//
// Example:
//   CadSniff s = sniffCadFormat("die.stp");
//   if (s.format == CadFormat::Step) ...
#pragma once

#include <filesystem>
#include <string>

namespace sdfdem {

enum class CadFormat { None, Step, Iges };

struct CadSniff {
    CadFormat format = CadFormat::None;
    /// The format the extension names (.step/.stp → Step, .iges/.igs → Iges), else None.
    CadFormat extensionClaims = CadFormat::None;
    std::string schema;  ///< STEP: the FILE_SCHEMA name when found in the header
};

/// Reads at most the first 64 KiB of the file. A missing or unreadable file gives None.
CadSniff sniffCadFormat(const std::filesystem::path& path);

/// "STEP", "IGES" or "" for None.
const char* cadFormatName(CadFormat format);

}  // namespace sdfdem

// mesh2sdf's flags (mesh2sdf_command_line.h).
#include "tools/mesh2sdf/mesh2sdf_command_line.h"

namespace sdfdem {

Mesh2SdfOptions Mesh2SdfCommandLine::options(const cli::ProgramFront& front) const {
    Mesh2SdfOptions o = parsed;
    o.input = input;
    o.output = output;
    o.report = report;
    o.quiet = front.quiet();
    return o;
}

void declareMesh2SdfCommandLine(CLI::App& app, cli::ProgramFront& front,
                                Mesh2SdfCommandLine& line) {
    app.add_option("input", line.input,
                   "mesh or CAD file (STL, OBJ, PLY, OFF, glTF, 3MF, ...; STEP, IGES)")
        ->required();
    app.add_option("-o,--output", line.output, "output .vdb file")->required();
    app.add_option("--voxel", line.parsed.voxel,
                   "voxel size with unit (0.05mm), or auto (extent/200)")
        ->capture_default_str();
    app.add_option("--band", line.parsed.band, "exterior band: length (1mm) or voxels (3vox)")
        ->capture_default_str();
    app.add_option("--interior-band", line.parsed.interiorBand, "interior band, as --band")
        ->capture_default_str();
    app.add_option("--opening-search", line.parsed.openingSearch,
                   "measure the free space's narrowest opening up to this width, length or "
                   "voxels; recorded in the grid for the solver (0: not measured)")
        ->capture_default_str();
    app.add_option("--unit", line.parsed.unit,
                   "unit of the mesh coordinates: mm, cm, m, in (default mm; STEP/IGES: the "
                   "file's unit, which --unit overrides)");
    app.add_option("--mesh", line.parsed.meshName, "use only the mesh (or node) of this name");
    app.add_option("--solid", line.parsed.solid,
                   "STEP/IGES: use only this body (number from 1, or name)");
    app.add_option("--deflection", line.parsed.deflection,
                   "STEP/IGES: chord error allowed in the tessellation, length or voxels "
                   "(default 0.1vox)");
    app.add_option("--angular-deflection", line.parsed.angularDeflection,
                   "STEP/IGES: angle between adjacent facets allowed (deg or rad)")
        ->capture_default_str();
    app.add_option("--max-chord-error", line.parsed.maxChordError,
                   "STEP/IGES: warn when the achieved chord error exceeds this")
        ->capture_default_str();
    app.add_option("--name", line.parsed.gridName,
                   "grid name in the file (default: input file stem)");
    app.add_option("--sign", line.parsed.sign, "sign method: auto, pseudonormal, winding")
        ->capture_default_str();
    app.add_option("--search", line.parsed.search, "nearest-triangle search: leaf or tree")
        ->capture_default_str();
    app.add_flag("--invert", line.parsed.invert,
                 "the mesh bounds the cavity (free space), not the solid");
    app.add_flag("--check-self-intersections", line.parsed.checkSelfIntersections,
                 "find intersecting triangle pairs (CGAL PMP)");
    app.add_option("--report", line.report, "write a JSON report of the run");
    app.add_option("--max-memory", line.parsed.maxMemory,
                   "refuse runs needing more (default 80% of RAM)");
    front.addThreadsFlag(app, "worker threads (default: all cores)");
    front.addQuietFlag(app, "print only warnings and errors");
}

}  // namespace sdfdem

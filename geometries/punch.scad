// punch: the lower punch of the through-hole die (die_through.scad), a cylinder Ø 15.8 mm
// (0.1 mm radial clearance in the Ø 16 hole, far below a particle's size), 20 mm long, its
// face at z = 0; the scenario places it in the hole and [die_fill] draws it down.
include <common.scad>
diameter = 15.8;
length = 20;
column(diameter, -length, 0);

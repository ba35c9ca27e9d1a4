// die_through: the table with a cylindrical through-hole Ø 16 mm, for suction filling: the lower
// punch (punch.scad) stands in the hole and is drawn down while the shoe passes.
include <common.scad>
diameter = 16;
die_table() column(diameter, -table_size[2] - 1, 1);

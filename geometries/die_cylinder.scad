// die_cylinder: cylindrical die cavity Ø 16 mm, 12 mm deep, in the 140 × 60 × 20 mm table.
include <common.scad>
diameter = 16;
depth = 12;
die_table() column(diameter, -depth, 1);

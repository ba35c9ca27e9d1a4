// die_box: rectangular die cavity 24 mm (x) × 12 mm (y), 12 mm deep.
include <common.scad>
size = [24, 12];
depth = 12;
die_table() translate([-size[0] / 2, -size[1] / 2, -depth]) cube([size[0], size[1], depth + 1]);

// die_bushing: flanged bushing with a core rod — a flange Ø 26 mm, 4 mm deep, over a shaft
// Ø 16 mm down to 14 mm total depth, and a core rod Ø 10 mm standing in the middle up to the
// table top: an annular cavity with two depths and 3 mm thin sections.
include <common.scad>
flange_diameter = 26;
flange_depth = 4;
shaft_diameter = 16;
total_depth = 14;
core_diameter = 10;
die_table() difference() {
    union() {
        column(flange_diameter, -flange_depth, 1);
        column(shaft_diameter, -total_depth, 1);
    }
    column(core_diameter, -total_depth - 1, 2);
}

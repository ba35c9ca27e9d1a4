// silo: flat-bottomed cylindrical silo, inner Ø 60 mm, 80 mm high, with a central circular
// orifice of Ø `orifice` (shipped for 6, 8, 10, 12 mm): hopper discharge (Beverloo).
include <../common.scad>
inner_diameter = 60;
height = 80;
wall = 3;
orifice = 8;
difference() {
    column(inner_diameter + 2 * wall, -wall, height);
    column(inner_diameter, 0, height + 1);
    column(orifice, -wall - 1, 1);
}

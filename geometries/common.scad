// Shared parameters of the sdfdem die-filling CAD. Units: millimetres.
// Coordinates: the table top is the plane z = 0, x is the shoe's travel direction, the die
// opening is centred at x = y = 0.

table_size = [140, 60, 20];  // x ∈ [−70, 70], y ∈ [−30, 30], z ∈ [−20, 0]

// Chord error of every curved surface: the sagitta r (1 − cos(180°/n)) of an n-gon of radius
// r stays below this, 0.8% of the radius of a 1 mm particle (1% is the requirement).
chord_error = 0.004;

// Segments for a circle of radius r: the smallest multiple of 4 that keeps the chord error.
function fn_for(r) = 4 * ceil(180 / acos(1 - chord_error / r) / 4);

// The die table with a cavity cut from its top; `cavity()` is the children.
module die_table() {
    difference() {
        translate([-table_size[0] / 2, -table_size[1] / 2, -table_size[2]]) cube(table_size);
        children();
    }
}

// A cylinder from z0 to z1 (the cut overshoots the table top by 1 mm for a clean boolean).
module column(d, z0, z1) {
    translate([0, 0, z0]) cylinder(d = d, h = z1 - z0, $fn = fn_for(d / 2));
}

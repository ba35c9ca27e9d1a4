// shoe: the feed shoe — an open-bottom, open-top box, inner 40 (x) × 40 (y) × 30 (z) mm,
// walls 3 mm, its lower edge 0.2 mm above the table top (a gap narrower than any particle
// radius). Modelled at x = 0; the scenario places and moves it.
inner = [40, 40, 30];
wall = 3;
clearance = 0.2;
translate([0, 0, clearance]) difference() {
    translate([-inner[0] / 2 - wall, -inner[1] / 2 - wall, 0])
        cube([inner[0] + 2 * wall, inner[1] + 2 * wall, inner[2]]);
    translate([-inner[0] / 2, -inner[1] / 2, -1]) cube([inner[0], inner[1], inner[2] + 2]);
}

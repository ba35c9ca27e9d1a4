// die_gear: spur-gear die cavity — 12 teeth, module 1.75 mm (pitch Ø 21 mm), 20° pressure
// angle, involute flanks (flank_segments per flank), 12 mm deep.
//
// Involute of the base circle rb: r(t) = rb √(1 + t²) at polar angle t − atan t (t in radians).
// A tooth centred at angle c has its flanks start on the base circle at c ∓ hb, with
// hb = 90°/z + inv(α) (half the tooth's angular thickness at the pitch circle, π/(2z), plus the
// involute function inv α = tan α − α); below the base circle the flanks run radially to the
// root circle rf = rp − 1.25 m; the tip is the arc at ra = rp + m.
include <common.scad>
teeth = 12;
module_mm = 1.75;
pressure_angle = 20;
depth = 12;
flank_segments = 10;

rp = teeth * module_mm / 2;
rb = rp * cos(pressure_angle);
ra = rp + module_mm;
rf = rp - 1.25 * module_mm;
deg = 180 / PI;
inv_alpha = (tan(pressure_angle) - pressure_angle / deg) * deg;  // degrees
hb = 90 / teeth + inv_alpha;
ta = sqrt(pow(ra / rb, 2) - 1);
function roll(t) = (t - atan(t) / deg) * deg;  // polar angle of the involute, degrees
function polar(r, a) = [r * cos(a), r * sin(a)];
function arc(r, a0, a1) =
    let(n = max(1, ceil(abs(a1 - a0) / (360 / fn_for(r)))))
    [for (i = [1 : n - 1]) polar(r, a0 + (a1 - a0) * i / n)];

function tooth(c) = concat(
    [polar(rf, c - hb)],
    [for (i = [0 : flank_segments]) let(t = ta * i / flank_segments)
        polar(rb * sqrt(1 + t * t), c - hb + roll(t))],
    arc(ra, c - hb + roll(ta), c + hb - roll(ta)),
    [for (i = [flank_segments : -1 : 0]) let(t = ta * i / flank_segments)
        polar(rb * sqrt(1 + t * t), c + hb - roll(t))],
    [polar(rf, c + hb)],
    arc(rf, c + hb, c + 360 / teeth - hb));

profile = [for (k = [0 : teeth - 1]) each tooth(k * 360 / teeth)];

// `openscad -D print_profile=true` echoes the profile (geometries/make writes it to a file).
print_profile = false;
if (print_profile) for (p = profile) echo(str("PROFILE ", p[0], " ", p[1]));

die_table() translate([0, 0, -depth]) linear_extrude(height = depth + 1) polygon(profile);

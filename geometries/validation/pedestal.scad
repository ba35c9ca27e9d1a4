// pedestal: a cylinder of Ø `diameter` (120 mm), its top face the plane z = 0: the fixed base
// on which a poured heap forms; powder past its rim falls off (angle of repose, fixed-base cone).
include <../common.scad>
diameter = 120;
height = 10;
column(diameter, -height, 0);

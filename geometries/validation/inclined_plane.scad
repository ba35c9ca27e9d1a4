// inclined_plane: the flat plate tilted by `angle` about the y axis through the origin (the
// top face descends towards +x): slide and roll tests. Shipped at 20°.
angle = 20;
size = [100, 100, 5];
rotate([0, angle, 0]) translate([-size[0] / 2, -size[1] / 2, -size[2]]) cube(size);

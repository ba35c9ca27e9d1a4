// flat_plate: a 100 × 100 × 5 mm plate, its top face the plane z = 0 (drop, rest and
// energy tests).
size = [100, 100, 5];
translate([-size[0] / 2, -size[1] / 2, -size[2]]) cube(size);

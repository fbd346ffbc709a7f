# must fail: a coordinate name that is a C++ keyword
name: sled
coordinates: [x, class]
kinetic_energy: "x'^2/2"

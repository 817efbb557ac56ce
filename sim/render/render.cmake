# Off-screen rendering: OSMesa context, depth/color, Xtion noise, ground-truth grid. (sim-render)

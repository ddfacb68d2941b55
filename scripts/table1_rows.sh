# The paper's Table 1 rows on this machine's meshes: sourced by table1.sh and table1_ab.sh.
# Needs: bin (the CLI), data (CGAL's meshes), out (where the meshes go).
prep() {  # prep NAME COMMAND...
  [ -f "$out/$1.ply" ] || "${@:2}" -o "$out/$1.ply" -q
}
prep lion_30k "$bin" subdivide "$data/lion.off" --times 1
prep octahedron_4k "$bin" generate octahedron --subdivide 5
cp -n "$data/fandisk.off" "$out/fandisk.off"
prep nefertiti_4k "$bin" subdivide "$data/nefertiti.off" --times 2
cp -n "$data/mannequin-devil.off" "$out/mannequin-devil.off"
prep bunny_150k "$bin" subdivide "$data/bunny00.off" --times 1
prep cube_6k "$bin" subdivide "$data/cube.off" --scheme midpoint --times 5
prep armadillo_416k "$bin" subdivide "$data/armadillo.off" --times 2
prep mannequin_52k "$bin" subdivide "$data/mannequin-devil.off" --times 1
prep lion_476k "$bin" subdivide "$data/lion.off" --times 3
prep bunny_603k "$bin" subdivide "$data/bunny00.off" --times 2
# fig | mesh | method | options | paper #V | paper EMD | paper FPMD | paper SR | paper total
rows=(
  "3|lion_30k.ply|emd|--mu 0.1|30,563|4.26||0.29|5.08"
  "4|octahedron_4k.ply|fpmd|--t 0.8 --lambda 0.1 --tau 0.3 --mu 0.1|4098||0.34|0.04|0.51"
  "5&13|fandisk.off|fpmd|--t 0.8 --lambda 0.1 --tau 0.3 --mu 0.1|6475||0.56|0.08|0.93"
  "7|nefertiti_4k.ply|emd|--mu 0.1 --nu 1.0|4486|0.5||0.05|0.67"
  "8|mannequin-devil.off|emd|--mu 0.1|13,460|1.53||0.13|1.95"
  "10|bunny_150k.ply|emd|--mu 0.1|172,974|26.88||2.21|32.06"
  "12|cube_6k.ply|fpmd|--t 0.8 --lambda 0.1 --tau 0.3 --mu 0.1|6177||0.55|0.07|0.98"
  "14(a)|armadillo_416k.ply|fpmd|--t 0.6 --tau 0.6 --mu 0.1|501,500||36.82|10.41|53.35"
  "14(b)|mannequin_52k.ply|fpmd|--t 0.6 --tau 0.6 --mu 0.1 --nu 1.0|60,754||3.93|0.55|5.65"
)

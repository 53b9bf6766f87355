# models/ycb-scans: the networks of models/default (fast-model.yaml) for the five real YCB
# objects under BOP YCB-V's ids, trained on domain-randomized renders of their textured scans
# (training/README.md, "The real-object model").
extends: fast-model.yaml
data:
  objects: [4, 5, 6, 10, 12]
  object_names: {4: 005_tomato_soup_can, 5: 006_mustard_bottle, 6: 007_tuna_fish_can,
                 10: 011_banana, 12: 021_bleach_cleanser}

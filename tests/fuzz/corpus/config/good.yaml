poegrasp_config: 1
components:
  hello:
    class: test_greeter
    params:
      greeting: hey
      times: 3
      sigma_p: 0.02
      mesh: meshes/mug.stl
  hand:
    class: test_hand
  pair_a:
    class: test_pair
    params:
      first: "@hello"
      hand: "@hand"
      others: ["@hand", "@hello"]
  pair_b:
    class: test_pair
    params: {first: "@hello"}

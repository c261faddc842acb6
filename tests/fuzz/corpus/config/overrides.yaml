poegrasp_config: 1
components:
  hello: {class: test_greeter, params: {greeting: "hi", times: 1, sigma_p: 0.5}}
  pair: {class: test_pair, params: {first: "@hello", others: []}}

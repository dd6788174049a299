just: [a, list]

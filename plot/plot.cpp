// placeholder until plot lands

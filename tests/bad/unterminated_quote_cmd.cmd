set "K1 1

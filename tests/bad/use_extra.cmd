use a b

load data a b

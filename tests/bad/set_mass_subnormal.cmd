set m.head 1e-320

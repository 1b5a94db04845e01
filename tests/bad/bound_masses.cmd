bound masses -100 100

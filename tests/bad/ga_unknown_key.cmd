ga foo=3

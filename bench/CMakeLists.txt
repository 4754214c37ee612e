# One benchmark program per topic; each is also a CTest smoke test at its smallest size.

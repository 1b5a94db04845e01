plot stht z to x.png size=1e308x1

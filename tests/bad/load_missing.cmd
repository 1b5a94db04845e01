load data

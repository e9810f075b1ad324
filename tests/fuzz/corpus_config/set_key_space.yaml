#--set list .1=-
list: [3]

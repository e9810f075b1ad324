#--set list.1=9
list: [1, 2, 3]

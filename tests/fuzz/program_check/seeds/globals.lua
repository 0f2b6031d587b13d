local a = 1
go_to('x')
function helper() pick(a) end
count = 2

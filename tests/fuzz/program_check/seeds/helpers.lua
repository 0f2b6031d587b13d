local p = {1, 2}
function step(t) go_to(t) end
step(p)
print(math.floor(1.5))

-- what the builtin program writer produces for "carry green_object to (4, 0)"
local target = {x = 4.0, y = 0.0}
local ok, err = pcall(function()
  if not find("green_object") then error("green_object not found") end
  go_to(target)
  for i, v in ipairs({1, 2, 3}) do log(string.format("%d", v)) end
  local t = setmetatable({}, {__index = function() return 0 end})
  return t.missing + select("#", 1, 2)
end)
if not ok then stop() end
_ENV.go_to = nil

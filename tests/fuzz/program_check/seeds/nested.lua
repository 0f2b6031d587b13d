local function f()
  return function() os.exit() end
end

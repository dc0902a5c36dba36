-- droidlet_bridge: a libdroidlet agent's way into the game.
--
-- A TCP server on 127.0.0.1 (luasocket, so the mod must be in secure.trusted_mods) serving one
-- JSON object per line: {"id": N, "cmds": [{"op": ...}, ...]} is answered by one line
-- {"id": N, "results": [...], "events": {...}}, so an agent pays one server step for a whole
-- batch. Sockets are drained without blocking in a globalstep. Coordinates here are the game's
-- own; the C++ side converts to its frame.

local modname = core.get_current_modname()
local modpath = core.get_modpath(modname)
local log = function(level, msg) core.log(level, "[droidlet_bridge] " .. msg) end

local port = tonumber(core.settings:get("droidlet_bridge.port") or "30100")
local max_line = tonumber(core.settings:get("droidlet_bridge.max_line") or "1048576")
local max_box = tonumber(core.settings:get("droidlet_bridge.max_box") or "262144")

-- luasocket through the insecure environment, at load time (the only time it is granted).
local ie = core.request_insecure_environment()
if not ie then
  error("droidlet_bridge: add droidlet_bridge to secure.trusted_mods (it opens a TCP socket on 127.0.0.1)")
end
local socket
do
  -- socket.lua calls the global require, which mod security replaces: lend it the real one
  -- for this one load only.
  local secure_require = require
  require = ie.require
  local ok, mod = pcall(ie.require, "socket")
  require = secure_require
  if not ok then error("droidlet_bridge: luasocket (Debian lua-socket) could not be loaded: " .. tostring(mod)) end
  socket = mod
end

------------------------------------------------------------------------------------------------
-- Blocks: our names <-> node names, from blocks.json next to this file.

local blocks_file = io.open(modpath .. "/blocks.json", "r")
if not blocks_file then error("droidlet_bridge: blocks.json is missing from " .. modpath) end
local blocks_doc = core.parse_json(blocks_file:read("*a"))
blocks_file:close()
if type(blocks_doc) ~= "table" or type(blocks_doc.blocks) ~= "table" then
  error("droidlet_bridge: blocks.json: expected an object with a 'blocks' array")
end

local block_to_node = {}  -- "red wool" -> "wool:red"
local node_to_block = {}  -- "wool:red" -> "red wool"

local function own_node_name(block) return modname .. ":" .. block:gsub(" ", "_") end


for i, b in ipairs(blocks_doc.blocks) do
  if type(b.block) ~= "string" then error("droidlet_bridge: blocks.json: blocks[" .. (i - 1) .. "].block: expected a string") end
  local node = nil
  if type(b.game) == "string" and core.registered_nodes[b.game] then node = b.game end
  if not node then
    local own = b.own or {}
    node = own_node_name(b.block)
    local tile = modname .. "_white.png^[colorize:" .. (own.colour or "#FFFFFF") .. ":230"
    local def = {
      description = b.block .. " (droidlet)",
      tiles = {tile},
      groups = own.unbreakable and {unbreakable = 1, not_in_creative_inventory = 1} or {cracky = 3, oddly_breakable_by_hand = 3},
      is_ground_content = false,
    }
    if own.unbreakable then
      def.diggable = false
      def.on_blast = function() end
    end
    if own.glass then
      def.drawtype = "glasslike"
      def.use_texture_alpha = "blend"
      def.tiles = {tile .. "^[opacity:160"}
      def.paramtype = "light"
      def.sunlight_propagates = true
    end
    core.register_node(":" .. node, def)
  end
  block_to_node[b.block] = node
  node_to_block[node] = b.block
end
block_to_node["air"] = "air"
node_to_block["air"] = "air"

------------------------------------------------------------------------------------------------
-- Events since the last reply: node changes by anyone, chats. Bounded, oldest dropped.

-- Each connected client has its own queue, so every agent hears about every change.
local max_events = 10000
local clients = {}
local function push_event(key, e)
  for _, c in ipairs(clients) do
    local list = c.events[key]
    if #list >= max_events then
      table.remove(list, 1)
      c.events.dropped = c.events.dropped + 1
    end
    list[#list + 1] = e
  end
end
local function node_event(pos, before, after, cause)
  push_event("nodes", {pos = {pos.x, pos.y, pos.z}, before = before, after = after, cause = cause})
end

core.register_on_placenode(function(pos, newnode, placer, oldnode)
  local who = placer and placer:is_player() and placer:get_player_name() or ""
  node_event(pos, oldnode and oldnode.name or "air", newnode.name, who)
end)
core.register_on_dignode(function(pos, oldnode, digger)
  local who = digger and digger:is_player() and digger:get_player_name() or ""
  node_event(pos, oldnode.name, "air", who)
end)
core.register_on_chat_message(function(name, message)
  push_event("chats", {name = name, text = message})
  return false  -- everybody still sees it
end)

------------------------------------------------------------------------------------------------
-- Entities: the agent's body, stand-ins for scenario players, and mobs (minetest_game has none).

local next_eid = 1
local agent_obj = nil
local agent_state = {pitch = 0, holding = "", inventory = {}}
local fakes = {}  -- name -> object
local mobs = {}   -- eid -> object

local has_character = core.get_modpath("player_api") ~= nil
local function body_props(tag, colour)
  if has_character then
    return {visual = "mesh", mesh = "character.b3d", textures = {"character.png"}, visual_size = {x = 1, y = 1},
            collisionbox = {-0.3, 0, -0.3, 0.3, 1.7, 0.3}, nametag = tag, physical = false, static_save = false}
  end
  return {visual = "cube", textures = {}, visual_size = {x = 0.6, y = 1.7}, nametag = tag, physical = false,
          collisionbox = {-0.3, 0, -0.3, 0.3, 1.7, 0.3}, static_save = false}
end

core.register_entity(modname .. ":agent", {
  initial_properties = body_props("agent"),
  on_punch = function() return true end,  -- players cannot hurt the agent
})
core.register_entity(modname .. ":player", {
  initial_properties = body_props("player"),
  on_punch = function() return true end,
})
core.register_entity(modname .. ":mob", {
  initial_properties = {visual = "cube", textures = {}, visual_size = {x = 0.8, y = 0.8}, physical = false,
                        collisionbox = {-0.4, 0, -0.4, 0.4, 0.8, 0.4}, static_save = false, nametag = "mob"},
  on_punch = function() return true end,
})

local function vec(p, what)
  if type(p) ~= "table" or type(p[1]) ~= "number" or type(p[2]) ~= "number" or type(p[3]) ~= "number" then
    error((what or "pos") .. ": expected [x, y, z] numbers")
  end
  return {x = p[1], y = p[2], z = p[3]}
end
local function arr(p) return {p.x, p.y, p.z} end

local function valid(obj) return obj and obj:get_pos() ~= nil end

local function describe(obj, kind, name, eid)
  local p = obj:get_pos()
  local e = {kind = kind, name = name, eid = eid, pos = arr(p), yaw = obj:get_yaw() or 0, pitch = 0}
  local le = obj:get_luaentity()
  if le and le._pitch then e.pitch = le._pitch end
  return e
end

------------------------------------------------------------------------------------------------
-- Commands. Each takes the command table and returns a result table (errors are raised).

local ops = {}

local function mob_types()
  return {"cow", "sheep", "pig", "chicken", "horse", "rabbit", "wolf", "cat", "llama", "zombie", "skeleton",
          "spider", "creeper", "villager"}
end
local mob_colours = {cow = "#5a3a22", sheep = "#eeeeee", pig = "#f0a0a0", chicken = "#ffffff", horse = "#8b5a2b",
                     rabbit = "#c8b090", wolf = "#888888", cat = "#d08030", llama = "#d8c8a0", zombie = "#3a7a3a",
                     skeleton = "#d0d0d0", spider = "#302020", creeper = "#40c040", villager = "#a07050"}

function ops.ping() return {} end

function ops.hello(c)
  local table_out = {}
  for block, node in pairs(block_to_node) do table_out[#table_out + 1] = {block, node} end
  return {version = core.get_version().string, game = core.get_game_info and core.get_game_info().id or "",
          blocks = table_out, mob_types = mob_types(), max_line = max_line}
end

-- Generates/loads an area; "done" once the engine reports nothing left.
local emerges = {}
local next_ticket = 1
function ops.emerge(c)
  local ticket = next_ticket
  next_ticket = next_ticket + 1
  emerges[ticket] = false
  core.emerge_area(vec(c.p1, "p1"), vec(c.p2, "p2"), function(_, _, remaining)
    if remaining == 0 then emerges[ticket] = true end
  end)
  return {ticket = ticket}
end
function ops.emerge_done(c)
  return {done = emerges[c.ticket] == true}
end

-- Keeps an area active without any player near (so entities there stay alive).
function ops.forceload(c)
  local p1, p2 = vec(c.p1, "p1"), vec(c.p2, "p2")
  local n = 0
  for x = math.floor(p1.x / 16), math.floor(p2.x / 16) do
    for y = math.floor(p1.y / 16), math.floor(p2.y / 16) do
      for z = math.floor(p1.z / 16), math.floor(p2.z / 16) do
        if core.forceload_block({x = x * 16, y = y * 16, z = z * 16}, true) then n = n + 1 end
      end
    end
  end
  return {blocks = n}
end

local function node_of(block)
  local node = block_to_node[block]
  if not node then
    if type(block) == "string" and core.registered_nodes[block] then return block end  -- a game name passed through
    error("unknown block '" .. tostring(block) .. "'")
  end
  return node
end
local function block_of(node) return node_to_block[node] or node end

-- Fills a box with one block through a VoxelManip (world setup; not reported as changes).
function ops.fill(c)
  local p1, p2 = vec(c.p1, "p1"), vec(c.p2, "p2")
  local vol = (p2.x - p1.x + 1) * (p2.y - p1.y + 1) * (p2.z - p1.z + 1)
  if vol <= 0 or vol > max_box * 8 then error("fill: box of " .. vol .. " nodes (at most " .. (max_box * 8) .. ")") end
  local cid = core.get_content_id(node_of(c.block))
  local vm = core.get_voxel_manip()
  local e1, e2 = vm:read_from_map(p1, p2)
  local area = VoxelArea:new({MinEdge = e1, MaxEdge = e2})
  local data = vm:get_data()
  for z = p1.z, p2.z do
    for y = p1.y, p2.y do
      for i in area:iter(p1.x, y, z, p2.x, y, z) do data[i] = cid end
    end
  end
  vm:set_data(data)
  vm:write_to_map(true)
  return {count = vol}
end

-- Writes a box given as read_box answers it (palette + one index per node, x fastest), through a
-- VoxelManip: a whole scenario world in one command (world setup; not reported as changes).
function ops.write_box(c)
  local p1, p2 = vec(c.p1, "p1"), vec(c.p2, "p2")
  local vol = (p2.x - p1.x + 1) * (p2.y - p1.y + 1) * (p2.z - p1.z + 1)
  if vol <= 0 or vol > max_box then error("write_box: box of " .. vol .. " nodes (at most " .. max_box .. ")") end
  if type(c.palette) ~= "table" or type(c.data) ~= "table" or #c.data ~= vol then
    error("write_box: expected a palette and " .. vol .. " indices")
  end
  local cids = {}
  for i, b in ipairs(c.palette) do cids[i - 1] = core.get_content_id(node_of(b)) end
  local vm = core.get_voxel_manip()
  local e1, e2 = vm:read_from_map(p1, p2)
  local area = VoxelArea:new({MinEdge = e1, MaxEdge = e2})
  local data = vm:get_data()
  local n = 0
  for z = p1.z, p2.z do
    for y = p1.y, p2.y do
      for x = p1.x, p2.x do
        n = n + 1
        local cid = cids[c.data[n]]
        if not cid then error("write_box: data[" .. (n - 1) .. "]: no palette entry " .. tostring(c.data[n])) end
        data[area:index(x, y, z)] = cid
      end
    end
  end
  vm:set_data(data)
  vm:write_to_map(true)
  return {count = vol}
end

-- Sets listed nodes without reporting them (world setup): nodes = [[x, y, z, block], ...].
function ops.set_many(c)
  if type(c.nodes) ~= "table" then error("set_many: nodes: expected an array") end
  for i, n in ipairs(c.nodes) do
    core.set_node({x = n[1], y = n[2], z = n[3]}, {name = node_of(n[4])})
  end
  return {count = #c.nodes}
end

-- The agent's own edits: reported as changes with cause "agent".
function ops.place(c)
  local pos = vec(c.pos)
  local node = node_of(c.block)
  local before = core.get_node(pos).name
  if before == "ignore" then error("the area is not loaded") end
  if before == node then return {before = block_of(before)} end
  if before ~= "air" then error("the cell already holds " .. block_of(before)) end
  core.set_node(pos, {name = node})
  node_event(pos, before, node, "agent")
  return {before = "air"}
end

function ops.dig(c)
  local pos = vec(c.pos)
  local before = core.get_node(pos).name
  if before == "ignore" then error("the area is not loaded") end
  if before == "air" then error("there is no block (air)") end
  local def = core.registered_nodes[before]
  if def and def.groups and def.groups.unbreakable then error(block_of(before) .. " cannot be removed") end
  core.remove_node(pos)
  node_event(pos, before, "air", "agent")
  return {before = block_of(before)}
end

-- Nodes in a box: a palette of block names and one index per node, x fastest, then y, then z.
function ops.read_box(c)
  local p1, p2 = vec(c.p1, "p1"), vec(c.p2, "p2")
  local vol = (p2.x - p1.x + 1) * (p2.y - p1.y + 1) * (p2.z - p1.z + 1)
  if vol <= 0 or vol > max_box then error("read_box: box of " .. vol .. " nodes (at most " .. max_box .. ")") end
  local vm = core.get_voxel_manip()
  local e1, e2 = vm:read_from_map(p1, p2)
  local area = VoxelArea:new({MinEdge = e1, MaxEdge = e2})
  local data = vm:get_data()
  local palette, index_of, out = {}, {}, {}
  local n = 0
  for z = p1.z, p2.z do
    for y = p1.y, p2.y do
      for x = p1.x, p2.x do
        local cid = data[area:index(x, y, z)]
        local k = index_of[cid]
        if not k then
          palette[#palette + 1] = block_of(core.get_name_from_content_id(cid))
          k = #palette - 1
          index_of[cid] = k
        end
        n = n + 1
        out[n] = k
      end
    end
  end
  return {palette = palette, data = out}
end

function ops.spawn_agent(c)
  if valid(agent_obj) then agent_obj:remove() end
  agent_obj = core.add_entity(vec(c.pos), modname .. ":agent")
  if not agent_obj then error("could not add the agent entity (area not loaded?)") end
  agent_obj:set_properties({nametag = c.name or "agent"})
  agent_obj:set_yaw(c.yaw or 0)
  agent_state.pitch = c.pitch or 0
  return {}
end

local function agent()
  if not valid(agent_obj) then error("no agent body (spawn_agent first)") end
  return agent_obj
end

function ops.move_agent(c)
  local obj = agent()
  obj:move_to(vec(c.pos), true)
  return {pos = arr(obj:get_pos())}
end

function ops.look_agent(c)
  local obj = agent()
  if type(c.yaw) == "number" then obj:set_yaw(c.yaw) end
  if type(c.pitch) == "number" then
    agent_state.pitch = c.pitch
    obj:get_luaentity()._pitch = c.pitch
  end
  return {}
end

function ops.hold(c)
  agent_state.holding = c.item or ""
  return {}
end

-- Items lying on the ground are the engine's __builtin:item entities.
function ops.pick_up(c)
  local pos = vec(c.pos)
  local taken = {}
  for _, obj in ipairs(core.get_objects_inside_radius(pos, 0.9)) do
    local le = obj:get_luaentity()
    if le and le.name == "__builtin:item" and le.itemstring and le.itemstring ~= "" then
      local stack = ItemStack(le.itemstring)
      local block = block_of(stack:get_name())
      agent_state.inventory[block] = (agent_state.inventory[block] or 0) + stack:get_count()
      taken[#taken + 1] = {block, stack:get_count()}
      obj:remove()
    end
  end
  if #taken == 0 then error("there is nothing to pick up there") end
  return {taken = taken}
end

function ops.drop_item(c)
  local have = agent_state.inventory[c.item] or 0
  local count = c.count or 1
  if have < count then error("I have " .. have .. " " .. tostring(c.item)) end
  local item = block_to_node[c.item] or c.item
  if not core.add_item(vec(c.pos), ItemStack(item .. " " .. count)) then error("could not drop it there") end
  agent_state.inventory[c.item] = have - count
  if agent_state.inventory[c.item] == 0 then agent_state.inventory[c.item] = nil end
  return {}
end

-- Puts an item stack on the ground, as a player's drop would (world setup, tests).
function ops.add_item(c)
  local item = block_to_node[c.item] or c.item
  if not core.add_item(vec(c.pos), ItemStack(item .. " " .. (c.count or 1))) then error("could not add the item there") end
  return {}
end

-- Item stacks lying within a cell's reach: [[block, count, pos], ...].
function ops.items(c)
  local out = {}
  for _, obj in ipairs(core.get_objects_inside_radius(vec(c.pos), c.r or 1)) do
    local le = obj:get_luaentity()
    if le and le.name == "__builtin:item" and le.itemstring and le.itemstring ~= "" then
      local stack = ItemStack(le.itemstring)
      out[#out + 1] = {block_of(stack:get_name()), stack:get_count(), arr(obj:get_pos())}
    end
  end
  return {items = out}
end

function ops.say(c)
  core.chat_send_all("<" .. (c.as or "agent") .. "> " .. tostring(c.text))
  return {}
end

-- A scenario's player: a real player of that name if one is connected, else a stand-in entity.
function ops.set_player(c)
  local name = c.name
  if type(name) ~= "string" or name == "" then error("set_player: name: expected a string") end
  local real = core.get_player_by_name(name)
  if real then
    if c.pos then real:set_pos(vec(c.pos)) end
    if type(c.yaw) == "number" then real:set_look_horizontal(c.yaw) end
    if type(c.pitch) == "number" then real:set_look_vertical(-c.pitch) end
    return {real = true}
  end
  local obj = fakes[name]
  if not valid(obj) then
    if not c.pos then error("set_player: a new player needs pos") end
    obj = core.add_entity(vec(c.pos), modname .. ":player")
    if not obj then error("could not add the player entity (area not loaded?)") end
    obj:set_properties({nametag = name})
    fakes[name] = obj
  elseif c.pos then
    obj:set_pos(vec(c.pos))
  end
  if type(c.yaw) == "number" then obj:set_yaw(c.yaw) end
  if type(c.pitch) == "number" then obj:get_luaentity()._pitch = c.pitch end
  return {real = false}
end

function ops.spawn_mob(c)
  local t = c.type
  if not mob_colours[t] then error("no mob type '" .. tostring(t) .. "'") end
  local obj = core.add_entity(vec(c.pos), modname .. ":mob")
  if not obj then error("could not add the mob (area not loaded?)") end
  local col = mob_colours[t]
  local tex = modname .. "_white.png^[colorize:" .. col .. ":230"
  obj:set_properties({nametag = t, textures = {tex, tex, tex, tex, tex, tex}})
  local eid = next_eid
  next_eid = next_eid + 1
  local le = obj:get_luaentity()
  le._type = t
  le._eid = eid
  mobs[eid] = obj
  return {eid = eid}
end

function ops.move_mob(c)
  local obj = mobs[c.eid]
  if not valid(obj) then error("no mob " .. tostring(c.eid)) end
  obj:move_to(vec(c.pos), true)
  return {}
end

-- Removes the players' stand-ins and the mobs (a scenario's fresh start; the agent's body stays,
-- spawn_agent replaces it).
function ops.reset()
  for _, o in pairs(fakes) do if valid(o) then o:remove() end end
  for _, o in pairs(mobs) do if valid(o) then o:remove() end end
  fakes, mobs = {}, {}
  agent_state.inventory = {}
  agent_state.holding = ""
  return {}
end

-- Everything the agent perceives in one step.
function ops.observe(c)
  local out = {players = {}, entities = {}}
  for _, p in ipairs(core.get_connected_players()) do
    out.players[#out.players + 1] = {kind = "player", name = p:get_player_name(), pos = arr(p:get_pos()),
                                     yaw = p:get_look_horizontal(), pitch = -p:get_look_vertical(), real = true}
  end
  for name, o in pairs(fakes) do
    if valid(o) then
      local e = describe(o, "player", name, 0)
      e.real = false
      out.players[#out.players + 1] = e
    end
  end
  for eid, o in pairs(mobs) do
    if valid(o) then
      out.entities[#out.entities + 1] = describe(o, "mob", o:get_luaentity()._type, eid)
    else
      mobs[eid] = nil
    end
  end
  if valid(agent_obj) then
    out.agent = {pos = arr(agent_obj:get_pos()), yaw = agent_obj:get_yaw() or 0, pitch = agent_state.pitch,
                 holding = agent_state.holding}
    local inv = {}
    for k, v in pairs(agent_state.inventory) do inv[#inv + 1] = {k, v} end
    out.inventory = inv
  end
  return out
end

------------------------------------------------------------------------------------------------
-- The socket: accept and drain without blocking, one reply line per request line.

local server, err = socket.bind("127.0.0.1", port)
if not server then error("droidlet_bridge: cannot listen on 127.0.0.1:" .. port .. ": " .. tostring(err)) end
server:settimeout(0)
log("action", "listening on 127.0.0.1:" .. port)

local function reply(client, t)
  local ok, text = pcall(core.write_json, t)
  if not ok or not text then
    text = core.write_json({id = t.id, error = "reply could not be encoded: " .. tostring(text)})
  end
  client.out = client.out .. text .. "\n"
end

local function handle(client, line)
  local ok, req = pcall(core.parse_json, line)
  if not ok or type(req) ~= "table" then
    log("warning", "rejected a malformed line (" .. #line .. " bytes): not a JSON object")
    reply(client, {error = "malformed line: expected a JSON object"})
    return
  end
  if type(req.cmds) ~= "table" then
    log("warning", "rejected a request without a cmds array")
    reply(client, {id = req.id, error = "cmds: expected an array of commands"})
    return
  end
  local results = {}
  for i, c in ipairs(req.cmds) do
    local f = type(c) == "table" and ops[c.op]
    if not f then
      results[i] = {ok = false, error = "cmds[" .. (i - 1) .. "].op: unknown op '" .. tostring(type(c) == "table" and c.op) .. "'"}
    else
      local okc, res = pcall(f, c)
      if okc then
        res.ok = true
        results[i] = res
      else
        results[i] = {ok = false, error = tostring(res):gsub("^.-:%d+: ", "")}
      end
    end
  end
  local ev = client.events
  client.events = {nodes = {}, chats = {}, dropped = 0}
  local nodes = {}
  for i, e in ipairs(ev.nodes) do
    nodes[i] = {pos = e.pos, before = block_of(e.before), after = block_of(e.after), cause = e.cause}
  end
  ev.nodes = nodes
  reply(client, {id = req.id, results = results, events = ev})
end

core.register_globalstep(function()
  while true do
    local s = server:accept()
    if not s then break end
    s:settimeout(0)
    s:setoption("tcp-nodelay", true)
    clients[#clients + 1] = {sock = s, buf = "", out = "", skipping = false, events = {nodes = {}, chats = {}, dropped = 0}}
    log("action", "agent connected")
  end
  for i = #clients, 1, -1 do
    local c = clients[i]
    local closed = false
    while true do
      local line, rerr, partial = c.sock:receive("*l")
      if line then
        local full = c.buf .. line
        c.buf = ""
        if c.skipping then
          c.skipping = false
        elseif #full > max_line then
          log("warning", "rejected a line of " .. #full .. " bytes (at most " .. max_line .. ")")
          reply(c, {error = "line too long: at most " .. max_line .. " bytes"})
        else
          handle(c, full)
        end
      else
        if partial and partial ~= "" then c.buf = c.buf .. partial end
        if #c.buf > max_line then
          log("warning", "rejected a line of more than " .. max_line .. " bytes")
          reply(c, {error = "line too long: at most " .. max_line .. " bytes"})
          c.buf = ""
          c.skipping = true
        end
        if rerr == "closed" then closed = true end
        break
      end
    end
    if #c.out > 0 then
      local sent, serr, last = c.sock:send(c.out)
      local n = sent or last or 0
      c.out = c.out:sub(n + 1)
      if serr == "closed" then closed = true end
    end
    if closed then
      c.sock:close()
      table.remove(clients, i)
      log("action", "agent disconnected")
    end
  end
end)

core.register_on_shutdown(function()
  for _, c in ipairs(clients) do c.sock:close() end
  server:close()
end)

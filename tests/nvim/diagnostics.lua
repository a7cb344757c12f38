-- Headless Neovim as an asmc user's editor: opens ASMC_FILE, attaches `asmc lsp`
-- (ASMC_BIN) with Neovim's own LSP client, waits for the diagnostics, and writes them to
-- ASMC_OUT, one per line: `line:column code first line of the message` (0-based, as
-- vim.diagnostic keeps them). Works from Neovim 0.7 (start_client) to 0.11 (start).
local bin, file, out = os.getenv("ASMC_BIN"), os.getenv("ASMC_FILE"), os.getenv("ASMC_OUT")
vim.cmd("edit " .. vim.fn.fnameescape(file))
local buf = vim.api.nvim_get_current_buf()
local config = { name = "asmc", cmd = { bin, "lsp" }, root_dir = vim.fn.fnamemodify(file, ":h") }
local client = vim.lsp.start_client(config)
vim.lsp.buf_attach_client(buf, client)
local arrived = vim.wait(60000, function() return #vim.diagnostic.get(buf) > 0 end, 20)
local lines = {}
if not arrived then
  table.insert(lines, "no diagnostics arrived")
end
for _, d in ipairs(vim.diagnostic.get(buf)) do
  local code = d.code or (d.user_data and d.user_data.lsp and d.user_data.lsp.code) or "?"
  local first = vim.split(d.message, "\n", { plain = true })[1]
  table.insert(lines, string.format("%d:%d %s %s", d.lnum, d.col, code, first))
end
table.sort(lines)
vim.fn.writefile(lines, out)
vim.lsp.stop_client(client)
vim.cmd("qa!")

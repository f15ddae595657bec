// The rdsl extension: starts `rdsl lsp` (the command of the setting rdsl.server.command)
// for .rdsl files and passes it the `rdsl` settings.
"use strict";
const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const config = vscode.workspace.getConfiguration("rdsl");
  const [command, ...args] = config.get("server.command", ["rdsl", "lsp"]);
  const serverOptions = { command, args, transport: TransportKind.stdio };
  const clientOptions = {
    documentSelector: [{ language: "rdsl" }],
    initializationOptions: {
      rdsl: {
        robot: config.get("robot"), urdf: config.get("urdf"), srdf: config.get("srdf"),
        liveApi: config.get("liveApi"),
      },
    },
    synchronize: { configurationSection: "rdsl" },
  };
  client = new LanguageClient("rdsl", "rdsl language server", serverOptions, clientOptions);
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };

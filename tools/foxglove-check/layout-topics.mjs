// The topics a Foxglove layout's panels read (docs/foxglove/layout.json): 3D panels' `topics`,
// Image panels' `imageMode.imageTopic`, Plot paths up to the first "." (message paths are
// "/topic.field[:].field"). Shared by foxglove-check (the live bridge) and mcap-check (a file).
// Returns a Map topic -> the panel id that reads it.
export function layoutTopics(config) {
  const wanted = new Map();
  for (const [id, panel] of Object.entries(config.configById)) {
    const kind = id.split("!")[0];
    if (kind === "3D") for (const t of Object.keys(panel.topics ?? {})) wanted.set(t, id);
    if (panel.imageMode?.imageTopic) wanted.set(panel.imageMode.imageTopic, id);
    if (kind === "Plot") for (const p of panel.paths ?? []) wanted.set(p.value.split(".")[0], id);
  }
  return wanted;
}

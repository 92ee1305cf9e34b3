// The project panel's files grouped by folder, its filter, and where a README's links go:
// pure, so that the unit tests (tests/units.test.mjs) check the rules without a browser.
import { joinPath } from "../diagram/load";

export interface Listed {
  path: string;
  name: string;
  doc: string;
}

export interface FolderGroup<T extends Listed> {
  folder: string; // the folder's path in the project, "." for its top
  files: T[];
  open: boolean; // shown unfolded unless the user folded it
}

/** "diagrams/tutorials/02-drive-a-square/square.diagram.json" -> its folder. */
export function folderOf(path: string): string {
  const at = path.lastIndexOf("/");
  return at < 0 ? "." : path.slice(0, at);
}

/** Test data (the tests/ folder: broken files, fixtures) starts folded: a student opening the
 *  repository sees the diagrams first. */
export function foldedAtFirst(folder: string): boolean {
  return folder === "tests" || folder.startsWith("tests/");
}

/** A file the filter keeps: every word of it is in the file's name, path or doc (any case). */
export function matchesFilter(f: Listed, filter: string): boolean {
  const words = filter.toLowerCase().split(/\s+/).filter(Boolean);
  if (!words.length) return true;
  const text = `${f.name}\n${f.path}\n${f.doc}`.toLowerCase();
  return words.every((w) => text.includes(w));
}

/** The files (in the order given) grouped by folder, folders in the order of their first
 *  file. A folder is open when the user unfolded it (`toggled` true), or by default unless it
 *  is test data; while a filter is on, or when it holds the active file, it is always open. */
export function groupByFolder<T extends Listed>(
  files: T[],
  opts: { active?: string | null; filtering?: boolean; toggled?: Record<string, boolean> } = {},
): FolderGroup<T>[] {
  const groups = new Map<string, T[]>();
  for (const f of files) {
    const folder = folderOf(f.path);
    const list = groups.get(folder);
    if (list) list.push(f);
    else groups.set(folder, [f]);
  }
  return [...groups].map(([folder, list]) => {
    const byUser = opts.toggled?.[folder];
    const holdsActive = !!opts.active && list.some((f) => f.path === opts.active);
    const open = !!opts.filtering || holdsActive || (byUser ?? !foldedAtFirst(folder));
    return { folder, files: list, open };
  });
}

/** Where a link of the README at `path` goes: another file of the project (and the heading
 *  it names, "sensorgps" of "../docs/blocks.md#sensorgps"), or outside. */
export function readmeTarget(
  path: string,
  href: string,
): { project: string; anchor: string } | { outside: string } | null {
  if (!href || href.startsWith("#")) return null;
  if (/^[a-z][a-z0-9+.-]*:/i.test(href)) return /^https?:/i.test(href) ? { outside: href } : null;
  const [file, anchor = ""] = href.split("#");
  const bare = file.split("?")[0];
  if (!bare) return null;
  return { project: joinPath(folderOf(path), decodeURIComponent(bare)), anchor };
}

/** A heading's anchor as GitHub makes it: lower case, punctuation dropped, blanks as dashes
 *  (tests/cli/tutorials_test.cpp checks the READMEs' links against the same rule). */
export function anchorOf(heading: string): string {
  return heading
    .toLowerCase()
    .replace(/[^\p{L}\p{N} _-]/gu, "")
    .replace(/ /g, "-");
}


/** The diagram a README's picture was drawn from: scripts/tutorial-pictures.sh names the
 *  picture of a diagram after its path from the README's folder, "../" left out and folders
 *  joined by '-' ("paper-literal-follower.diagram.svg" for ../../paper-literal/follower.diagram.json).
 *  `picture` is the picture's project path; null when no diagram of `diagrams` has that name. */
export function pictureDiagram(readme: string, picture: string, diagrams: string[]): string | null {
  if (!picture.endsWith(".diagram.svg")) return null;
  const folder = folderOf(readme);
  if (folderOf(picture) !== folder) return null;
  const want = picture.slice(folder === "." ? 0 : folder.length + 1).replace(/\.svg$/, ".json");
  const from = folder === "." ? [] : folder.split("/");
  for (const d of diagrams) {
    const parts = d.split("/");
    let common = 0;
    while (common < from.length && common < parts.length - 1 && from[common] === parts[common]) ++common;
    if (parts.slice(common).join("-") === want) return d;
  }
  return null;
}

# Recipes of cached outputs, sourced by train_models. A data set or model FILE records beside it
# FILE.recipe: the arguments it was made with, one per line, each file among them (FILE or
# key:=FILE) followed by its sha256, so an output is remade when its arguments change or when a
# file it was made from was remade.

# recipe ARGS...: prints the recipe of ARGS
recipe() {
  local a f
  for a in "$@"; do
    f=${a#*:=}
    if [ -f "$f" ]; then echo "$a sha256:$(sha256sum "$f" | cut -d' ' -f1)"; else echo "$a"; fi
  done
}

# same_recipe RECIPE_FILE TEXT: RECIPE_FILE holds TEXT
same_recipe() { [ -f "$1" ] && [ "$(cat "$1")" = "$2" ]; }

# cached OUTPUT RECIPE_FILE TEXT: OUTPUT is there (not empty) and was made with the recipe TEXT
cached() { [ -s "$1" ] && same_recipe "$2" "$3"; }

# write_recipe RECIPE_FILE TEXT: writes TEXT, atomically
write_recipe() { printf '%s\n' "$2" >"$1.tmp" && mv -f "$1.tmp" "$1"; }

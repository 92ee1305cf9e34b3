import { defineConfig } from "vite";

// base './': the bundle is served by `formica studio` under any path and is inlined
// into report.html, so every asset URL is relative. No plugin: esbuild compiles TSX
// (tsconfig "jsx": "react-jsx").
export default defineConfig({
  base: "./",
  build: {
    outDir: "dist",
    emptyOutDir: true,
    chunkSizeWarningLimit: 3000,
    assetsInlineLimit: 0,
    // Fixed names, one script and one style sheet: report.html inlines exactly these two.
    rollupOptions: {
      // React Flow's "use client" means nothing outside React Server Components.
      onwarn(warning, warn) {
        if (warning.code !== "MODULE_LEVEL_DIRECTIVE") warn(warning);
      },
      output: {
        entryFileNames: "assets/studio.js",
        chunkFileNames: "assets/[name].js",
        assetFileNames: "assets/studio[extname]",
        inlineDynamicImports: true,
      },
    },
  },
  server: {
    proxy: { "/api": "http://127.0.0.1:8765" },
  },
});

// The streaming one-body glTF writer (GlbWriter) from C#: SMPL-X expressions as
// morph targets and a weights track (make_hands.py's smplx_face.npz, ctest's
// whole_body_face fixture beside MVFIT_TEST_SMPLH), read back with the tests'
// JSON reader and compared byte for byte with the C API's writer; a body take
// without expressions equals Export.Glb's and a version 1 options struct's;
// every refusal.
using System;
using System.IO;
using System.Linq;
using System.Runtime.InteropServices;
using System.Text;

namespace Mvfit.Tests
{
    public static class GlbWriterTests
    {
        const int E = 10, F = 6;
        static readonly double[] Betas = { 0.7, -0.4 };

        // The C API directly (mvfit/export.h), to compare with the binding.
        [StructLayout(LayoutKind.Sequential)]
        struct OptionsV2 { public uint version, z_up; public double fps; public UIntPtr num_expression; }
        [StructLayout(LayoutKind.Sequential)]
        struct OptionsV1 { public uint version, z_up; public double fps; }
        [DllImport("mvfit")] static extern int mvfit_glb_options_init(ref OptionsV2 o, uint version);
        [DllImport("mvfit", EntryPoint = "mvfit_glb_options_init")] static extern int InitV1(ref OptionsV1 o, uint version);
        [DllImport("mvfit")] static extern int mvfit_glb_writer_new(out IntPtr w, byte[] path, IntPtr model, ref OptionsV2 o);
        [DllImport("mvfit", EntryPoint = "mvfit_glb_writer_new")] static extern int NewV1(out IntPtr w, byte[] path, IntPtr model,
            ref OptionsV1 o);
        [DllImport("mvfit")] static extern int mvfit_glb_writer_add_frames(IntPtr w, double[] poses, double[] trans,
            double[] expressions, UIntPtr n);
        [DllImport("mvfit")] static extern int mvfit_glb_writer_finish(IntPtr w, double[] betas, UIntPtr n);
        [DllImport("mvfit")] static extern void mvfit_glb_writer_free(IntPtr w);
        [DllImport("mvfit")] static extern int mvfit_model_load(out IntPtr m, byte[] path);
        [DllImport("mvfit")] static extern int mvfit_model_new_default(out IntPtr m);
        [DllImport("mvfit")] static extern void mvfit_model_free(IntPtr m);

        static byte[] Utf8z(string s) { return Encoding.UTF8.GetBytes(s + "\0"); }

        static string FacePath()
        {
            string p = Environment.GetEnvironmentVariable("MVFIT_TEST_SMPLH");
            return string.IsNullOrEmpty(p) ? null : Path.Combine(Path.GetDirectoryName(p), "smplx_face.npz");
        }

        static string Tmp(string name)
        {
            return Path.Combine(Path.GetTempPath(),
                                "mvfit-cs-" + System.Diagnostics.Process.GetCurrentProcess().Id + "-" + name);
        }

        /// <summary>The fixture's SMPL-X with a face, or null outside ctest (WholeBodyTests reports the skip).</summary>
        static Model FaceModel()
        {
            string p = FacePath();
            return p == null ? null : Model.Load(p);
        }

        /// <summary>F frames: the root turning, an arm raised, the jaw opening, every frame its
        /// own expression (magnitudes up to 1.5). poses [F][3J], trans [F][3], expr [F][E].</summary>
        static void Take(int joints, out double[] poses, out double[] trans, out double[] expr)
        {
            int P = 3 * joints;
            poses = new double[P * F];
            trans = new double[3 * F];
            expr = new double[E * F];
            for (int f = 0; f < F; f++)
            {
                poses[P * f + 1] = 0.3 * f;
                poses[P * f + 3 * 16 + 2] = -0.9;
                poses[P * f + 3 * 22] = 0.05 * f;
                trans[3 * f] = 0.1 * f; trans[3 * f + 1] = 0.9; trans[3 * f + 2] = -0.05 * f;
                for (int e = 0; e < E; e++) expr[E * f + e] = 1.5 * Math.Sin(0.7 * f + 1.1 * e);
            }
        }

        static T[] Slice<T>(T[] a, int from, int count) { return a.Skip(from).Take(count).ToArray(); }

        static byte[] ReadAndDelete(string path)
        {
            byte[] b = File.ReadAllBytes(path);
            File.Delete(path);
            return b;
        }

        // The float32 values of accessor a (tightly packed, as mvfit writes them).
        static float[] Floats(object g, byte[] b, int binStart, int a)
        {
            object acc = Json.Arr(Json.Get(g, "accessors"))[a];
            Check.Equal(5126.0, (double)Json.Get(acc, "componentType"), "FLOAT accessor");
            string type = (string)Json.Get(acc, "type");
            int width = type == "SCALAR" ? 1 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : -1;
            Check.True(width > 0, "accessor type " + type);
            object view = Json.Arr(Json.Get(g, "bufferViews"))[(int)(double)Json.Get(acc, "bufferView")];
            int start = binStart + (int)((double?)Json.Get(view, "byteOffset") ?? 0) + (int)((double?)Json.Get(acc, "byteOffset") ?? 0);
            var v = new float[width * (int)(double)Json.Get(acc, "count")];
            for (int i = 0; i < v.Length; i++) v[i] = BitConverter.ToSingle(b, start + 4 * i);
            return v;
        }

        public static void StructLayoutMatchesC()
        {
            Type t = typeof(GlbWriter).Assembly.GetType("Mvfit.NativeGlbOptions");
            Check.Equal(16 + IntPtr.Size, Marshal.SizeOf(t), "mvfit_glb_options (version 2)");
            Check.Equal(16, (int)Marshal.OffsetOf(t, "num_expression"), "num_expression offset (version 1 ends there)");
            var o = new GlbOptions();
            Check.True(!o.ZUp && o.Fps == 30 && o.NumExpression == 0, "the library's defaults");
        }

        public static void ExpressionsBecomeMorphTargetsAndAWeightsTrack()
        {
            Model m = FaceModel();
            if (m == null) return;
            using (m)
            {
                Check.Equal(E, m.NumExpression, "expression directions");
                double[] poses, trans, expr;
                Take(m.JointCount, out poses, out trans, out expr);
                int P = m.PoseParamCount;
                string path = Tmp("expr.glb");
                using (var w = new GlbWriter(path, m, new GlbOptions { NumExpression = E }))
                {
                    w.AddFrames(Slice(poses, 0, 2 * P), Slice(trans, 0, 6), Slice(expr, 0, 2 * E));
                    // Lengths are checked by the binding before the library is called.
                    MvfitException e = Check.Throws(ErrorCode.Shape,
                        () => w.AddFrames(Slice(poses, 2 * P, 2 * P), Slice(trans, 6, 6), Slice(expr, 2 * E, 2 * E - 1)),
                        "expressions of the wrong length");
                    Check.True(e.Message.Contains("[frames][10]"), e.Message);
                    Check.Throws(ErrorCode.Shape, () => w.AddFrames(new double[72], new double[3], new double[E]), "SMPL's 72 values");
                    // A NaN in the second frame of a batch: the library refuses it whole.
                    double[] nan = Slice(expr, 2 * E, 4 * E);
                    nan[E + 4] = double.NaN;
                    e = Check.Throws(ErrorCode.NonFinite,
                        () => w.AddFrames(Slice(poses, 2 * P, 4 * P), Slice(trans, 6, 12), nan), "a NaN expression");
                    Check.True(e.Message.Contains("expressions"), e.Message);
                    w.AddFrames(Slice(poses, 2 * P, 4 * P), Slice(trans, 6, 12), Slice(expr, 2 * E, 4 * E));
                    Check.True(!File.Exists(path), "nothing before Finish");
                    w.Finish(Betas);
                    Check.Throws(ErrorCode.InvalidArgument, () => w.Add(Slice(poses, 0, P), new double[3]), "finished");
                }
                byte[] b = ReadAndDelete(path);

                // The C API's writer, the same frames in one batch: the same bytes (the
                // refused batches added nothing).
                string cPath = Tmp("expr_c.glb");
                var o = new OptionsV2();
                Check.Equal(0, mvfit_glb_options_init(ref o, 2), "init");
                o.num_expression = new UIntPtr(E);
                IntPtr cm, cw;
                Check.Equal(0, mvfit_model_load(out cm, Utf8z(FacePath())), "the C API's model");
                Check.Equal(0, mvfit_glb_writer_new(out cw, Utf8z(cPath), cm, ref o), "new");
                Check.Equal(0, mvfit_glb_writer_add_frames(cw, poses, trans, expr, new UIntPtr(F)), "add_frames");
                Check.Equal(0, mvfit_glb_writer_finish(cw, Betas, new UIntPtr(2)), "finish");
                mvfit_glb_writer_free(cw);
                mvfit_model_free(cm);
                Check.True(b.SequenceEqual(ReadAndDelete(cPath)), "the binding's file is the C API's, byte for byte");

                int bin, binStart;
                object g = Json.ReadGlb(b, out bin, out binStart);
                var meshes = Json.Arr(Json.Get(g, "meshes"));
                Check.Equal(1, meshes.Count, "one mesh");
                var targets = Json.Arr(Json.Get(Json.Arr(Json.Get(meshes[0], "primitives"))[0], "targets"));
                Check.Equal(E, targets.Count, "one morph target per expression direction");
                var names = Json.Arr(Json.Get(Json.Get(meshes[0], "extras"), "targetNames"));
                Check.Equal(E, names.Count, "target names");
                for (int i = 0; i < E; i++) Check.Equal("expression_" + i, (string)names[i], "target name");
                foreach (object t in targets)
                {
                    float[] d = Floats(g, b, binStart, (int)(double)Json.Get(t, "POSITION"));
                    Check.Equal(3 * m.NumVertices, d.Length, "a displacement per vertex");
                    Check.True(d.Any(x => Math.Abs(x) > 1e-4), "a target that moves the face");
                }
                // The weights track: on the mesh node, a key per frame, the values given as float32.
                var nodes = Json.Arr(Json.Get(g, "nodes"));
                int meshNode = nodes.FindIndex(n => Json.Get(n, "mesh") != null);
                object anim = Json.Arr(Json.Get(g, "animations"))[0];
                object ch = Json.Arr(Json.Get(anim, "channels")).First(c => (string)Json.Get(Json.Get(c, "target"), "path") == "weights");
                Check.Equal((double)meshNode, (double)Json.Get(Json.Get(ch, "target"), "node"), "weights on the mesh node");
                object smp = Json.Arr(Json.Get(anim, "samplers"))[(int)(double)Json.Get(ch, "sampler")];
                float[] times = Floats(g, b, binStart, (int)(double)Json.Get(smp, "input"));
                Check.Equal(F, times.Length, "one key per frame");
                float[] weights = Floats(g, b, binStart, (int)(double)Json.Get(smp, "output"));
                Check.Equal(F * E, weights.Length, "E weights per frame");
                for (int i = 0; i < weights.Length; i++) Check.Equal((float)expr[i], weights[i], "weight " + i);
            }
        }

        public static void ExpressionCountsTheWritersCannotTakeAreRefused()
        {
            Model m = FaceModel();
            if (m == null) return;
            using (m)
            using (Model body = Model.Default())
            {
                string path = Tmp("refused.glb");
                MvfitException e = Check.Throws(ErrorCode.InvalidArgument,
                    () => new GlbWriter(path, m, new GlbOptions { NumExpression = E + 1 }).Dispose(), "more than the model's");
                Check.True(e.Message.Contains("exceeds the model's 10 expression directions"), e.Message);
                Check.Throws(ErrorCode.InvalidArgument, () => new GlbWriter(path, body, new GlbOptions { NumExpression = 1 }).Dispose(),
                             "a model without expression directions");
                Check.Throws(ErrorCode.InvalidArgument, () => new GlbWriter(path, m, new GlbOptions { NumExpression = -1 }).Dispose(),
                             "a negative count");
                double[] poses, trans, expr;
                Take(m.JointCount, out poses, out trans, out expr);
                var withExpr = new GlbOptions { NumExpression = E };
                e = Check.Throws(ErrorCode.InvalidArgument, () => Export.Glb(path, m, Betas, poses, trans, withExpr), "the one-shot writer");
                Check.True(e.Message.Contains("mvfit_glb_writer_add_frames"), e.Message);
                Check.Throws(ErrorCode.InvalidArgument, () => new GlbSceneWriter(path, m, withExpr).Dispose(), "the scene");
                Check.True(!File.Exists(path), "no file");
                // E = 0 on the face model: no expression values, no targets.
                using (var w = new GlbWriter(path, m))
                {
                    Check.Throws(ErrorCode.Shape, () => w.AddFrames(poses, trans, expr), "expressions on a writer of E = 0");
                    w.AddFrames(poses, trans, null);
                    w.Finish(null);
                }
                int bin;
                object g = Json.ReadGlb(ReadAndDelete(path), out bin);
                object prim = Json.Arr(Json.Get(Json.Arr(Json.Get(g, "meshes"))[0], "primitives"))[0];
                Check.Equal(0, Json.Arr(Json.Get(prim, "targets")).Count, "no morph targets");
            }
        }

        public static void ABodyTakeStreamsToExportGlbsFile()
        {
            Model m = ModelTests.Shared;
            double[] poses, trans, expr;
            Take(m.JointCount, out poses, out trans, out expr);
            int P = m.PoseParamCount;
            string oneShot = Tmp("oneshot.glb"), path = Tmp("streamed.glb"), v1 = Tmp("v1.glb");
            Export.Glb(oneShot, m, new[] { 0.5 }, poses, trans, true, 60);
            using (var w = new GlbWriter(path, m, new GlbOptions { ZUp = true, Fps = 60 }))
            {
                Check.Throws(ErrorCode.InvalidArgument, () => w.Finish(new[] { 0.5 }), "no frame yet");
                w.Add(Slice(poses, 0, 4 * P), Slice(trans, 0, 12));
                w.Add(Slice(poses, 4 * P, 2 * P), Slice(trans, 12, 6));
                Check.Throws(ErrorCode.InvalidArgument, () => w.Finish(new double[m.NumBetas + 1]), "too many betas");
                double[] nan = Slice(poses, 0, P);
                nan[5] = double.NaN;
                Check.Throws(ErrorCode.NonFinite, () => w.Add(nan, new double[3]), "a NaN pose");
                Check.Throws(ErrorCode.Shape, () => w.Add(Slice(poses, 0, 2 * P), new double[3]), "trans of one frame for two");
                w.Finish(new[] { 0.5 });
            }
            // A version 1 options struct (16 bytes, no num_expression) still writes the same take.
            var o = new OptionsV1();
            Check.Equal(0, InitV1(ref o, 1), "init version 1");
            o.z_up = 1;
            o.fps = 60;
            IntPtr cm, cw;
            Check.Equal(0, mvfit_model_new_default(out cm), "the C API's default model");
            Check.Equal(0, NewV1(out cw, Utf8z(v1), cm, ref o), "new (version 1)");
            Check.Equal(0, mvfit_glb_writer_add_frames(cw, poses, trans, expr, new UIntPtr(F)), "add_frames (E = 0: ignored)");
            Check.Equal(0, mvfit_glb_writer_finish(cw, new[] { 0.5 }, new UIntPtr(1)), "finish");
            mvfit_glb_writer_free(cw);
            mvfit_model_free(cm);
            byte[] a = ReadAndDelete(oneShot), b = ReadAndDelete(path), c = ReadAndDelete(v1);
            Check.True(a.SequenceEqual(b), "GlbWriter's file is Export.Glb's, byte for byte");
            Check.True(a.SequenceEqual(c), "a version 1 struct writes the same file");
            // Disposed unfinished: nothing at the path; a missing folder is an I/O error.
            string p2 = Tmp("unfinished1.glb");
            using (var w = new GlbWriter(p2, m)) w.Add(poses, trans);
            Check.True(!File.Exists(p2), "an unfinished writer leaves no file");
            Check.Throws(ErrorCode.Io, () => new GlbWriter(Path.Combine(Path.GetTempPath(), "no-such-dir-mvfit", "x.glb"), m).Dispose(),
                         "missing folder");
        }
    }
}

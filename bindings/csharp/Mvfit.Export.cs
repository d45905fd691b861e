// Mvfit.Export.cs - writing meshes and animated glTF takes (mvfit/export.h).
using System;
using System.Runtime.InteropServices;

namespace Mvfit
{
    public enum MeshFormat : int { Obj = 0, Ply = 1 }

    /// <summary>C struct mvfit_glb_options (version 2; a version 1 struct is its first 16 bytes).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeGlbOptions
    {
        public uint version;
        public uint z_up;
        public double fps;
        public UIntPtr num_expression;  // version 2
    }

    /// <summary>Options of the glTF writers (mvfit_glb_options); the constructor sets the
    /// library's defaults (Y-up, 30 fps, no expression).</summary>
    public sealed class GlbOptions
    {
        public bool ZUp;        // the poses are in a Z-up world (Pose2Sim, Qualisys): rotated into glTF's Y-up
        public double Fps;      // frames per second of the take
        /// <summary>Expression coefficients per frame, 0 to Model.NumExpression: the mesh carries
        /// that many of the model's expression directions as morph targets and the animation a
        /// weights track (GlbWriter.AddFrames). Only GlbWriter takes a value above 0; Export.Glb
        /// and GlbSceneWriter refuse it (InvalidArgument).</summary>
        public int NumExpression;

        public GlbOptions()
        {
            NativeGlbOptions o = Init();
            ZUp = o.z_up != 0;
            Fps = o.fps;
            NumExpression = (int)o.num_expression.ToUInt64();
        }

        static NativeGlbOptions Init()
        {
            var o = new NativeGlbOptions();
            Native.Check(Native.mvfit_glb_options_init(ref o, 2));
            return o;
        }

        internal NativeGlbOptions ToNative()
        {
            if (NumExpression < 0) throw new MvfitException(ErrorCode.InvalidArgument, "NumExpression must be >= 0");
            NativeGlbOptions o = Init();
            o.z_up = ZUp ? 1u : 0u;
            o.fps = Fps;
            o.num_expression = new UIntPtr((uint)NumExpression);
            return o;
        }

        internal static NativeGlbOptions Of(GlbOptions options) { return (options ?? new GlbOptions()).ToNative(); }
    }

    /// <summary>Checks a batch of frames for the glTF writers: poses [frames][poseLength] and
    /// trans [frames][3] flattened; returns the frame count.</summary>
    internal static class GlbFrames
    {
        internal static int Count(double[] poses, double[] trans, int poseLength)
        {
            if (poses == null || poses.Length == 0 || poses.Length % poseLength != 0)
                throw new MvfitException(ErrorCode.Shape, "poses must hold [frames][" + poseLength + "] values");
            int frames = poses.Length / poseLength;
            if (trans == null || trans.Length != 3 * frames)
                throw new MvfitException(ErrorCode.Shape, "trans must hold 3 values per frame (" + frames + " frames)");
            return frames;
        }
    }

    public static class Export
    {
        /// <summary>Writes a triangle mesh: vertices [N][3], faces [F][3] (0-based) flattened.</summary>
        public static void Mesh(string path, MeshFormat format, double[] vertices, int[] faces)
        {
            if (vertices == null || vertices.Length % 3 != 0) throw new ArgumentException("vertices must hold [N][3] values");
            if (faces == null || faces.Length % 3 != 0) throw new ArgumentException("faces must hold [F][3] values");
            Native.Check(Native.mvfit_mesh_write(Native.Utf8z(path), (int)format, vertices, (uint)(vertices.Length / 3),
                                                 faces, (uint)(faces.Length / 3)));
        }

        /// <summary>Writes a glTF 2.0 binary of a take: the model with betas baked in,
        /// skinned, animated by poses [frames][3J] (the model's pose values: 72 for
        /// SMPL) and trans [frames][3] (flattened).</summary>
        public static void Glb(string path, Model model, double[] betas, double[] poses, double[] trans,
                               bool zUp = false, double fps = 30)
        {
            Glb(path, model, betas, poses, trans, new GlbOptions { ZUp = zUp, Fps = fps });
        }

        /// <summary>As above with options (null: the defaults); options.NumExpression must be 0
        /// (expressions go through GlbWriter).</summary>
        public static void Glb(string path, Model model, double[] betas, double[] poses, double[] trans, GlbOptions options)
        {
            if (model == null) throw new ArgumentNullException("model");
            int per = model.PoseParamCount;
            if (poses == null || poses.Length == 0 || poses.Length % per != 0)
                throw new ArgumentException("poses must hold [frames][" + per + "] values (this model has " +
                                            model.JointCount + " joints)");
            int frames = poses.Length / per;
            if (trans == null || trans.Length != 3 * frames)
                throw new MvfitException(ErrorCode.Shape, "trans must hold 3 values per frame (" + frames + " frames)");
            NativeGlbOptions o = GlbOptions.Of(options);
            betas = betas ?? new double[0];
            Native.Check(Native.mvfit_glb_write_model(Native.Utf8z(path), model.Handle, betas.Length == 0 ? null : betas,
                                                      new UIntPtr((uint)betas.Length), poses, trans, (uint)frames, ref o));
        }
    }

    internal sealed class GlbSceneWriterHandle : MvfitHandle
    {
        public GlbSceneWriterHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_glb_scene_writer_free(handle); return true; }
    }

    /// <summary>Several people of one take in one glTF 2.0 binary (mvfit_glb_scene_writer,
    /// mvfit/export.h): one skinned mesh and skeleton per person with its own shape, named
    /// "person_&lt;id&gt;", one animation; a person is hidden (root scale 0) in the scene's
    /// frames it has none in. Frames are streamed to a spool file next to the path, so
    /// memory does not grow with the take. The file appears only when Finish succeeds;
    /// disposing an unfinished writer leaves nothing at the path.</summary>
    public sealed class GlbSceneWriter : IDisposable
    {
        readonly GlbSceneWriterHandle handle;
        readonly int poseLength;

        /// <summary>Starts the scene at path for people of model (the writer keeps the
        /// model's data alive: the model may be disposed first).</summary>
        public GlbSceneWriter(string path, Model model, bool zUp = false, double fps = 30)
            : this(path, model, new GlbOptions { ZUp = zUp, Fps = fps }) { }

        /// <summary>As above with options (null: the defaults; NumExpression must be 0).</summary>
        public GlbSceneWriter(string path, Model model, GlbOptions options)
        {
            if (path == null) throw new ArgumentNullException("path");
            if (model == null) throw new ArgumentNullException("model");
            NativeGlbOptions o = GlbOptions.Of(options);
            Native.Check(Native.mvfit_glb_scene_writer_new(out handle, Native.Utf8z(path), model.Handle, ref o));
            poseLength = model.PoseParamCount;
        }

        public void Dispose() { handle.Dispose(); }

        /// <summary>Appends person personId's scene frames firstFrame.. : poses [frames][3J]
        /// and trans [frames][3] flattened. A person's frames come in increasing order (a
        /// frame skipped in between is one it is hidden in); people may be interleaved.
        /// On an error nothing of the batch is added.</summary>
        public void Add(int personId, long firstFrame, double[] poses, double[] trans)
        {
            int frames = GlbFrames.Count(poses, trans, poseLength);
            if (firstFrame < 0) throw new MvfitException(ErrorCode.InvalidArgument, "firstFrame must be >= 0");
            Native.Check(Native.mvfit_glb_scene_writer_add(handle, personId, new UIntPtr((ulong)firstFrame), poses, trans,
                                                           new UIntPtr((uint)frames)));
        }

        /// <summary>Sets (or replaces) person personId's shape (at most the model's betas; the rest 0).</summary>
        public void SetShape(int personId, double[] betas)
        {
            betas = betas ?? new double[0];
            Native.Check(Native.mvfit_glb_scene_writer_set_shape(handle, personId, betas.Length == 0 ? null : betas,
                                                                 new UIntPtr((uint)betas.Length)));
        }

        /// <summary>Writes the file (atomically). Every person with frames needs a shape and
        /// every shape a person with frames. Once it has succeeded every call throws
        /// InvalidArgument; after an I/O error the writer is spent (dispose it).</summary>
        public void Finish() { Native.Check(Native.mvfit_glb_scene_writer_finish(handle)); }
    }

    internal sealed class GlbWriterHandle : MvfitHandle
    {
        public GlbWriterHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_glb_writer_free(handle); return true; }
    }

    /// <summary>The streaming writer of one body's take (mvfit_glb_writer, mvfit/export.h):
    /// frames come in batches and go to a spool file next to the path, so memory does not
    /// grow with the take; the shape is given at the end. The file is byte for byte
    /// Export.Glb's for the same frames, shape and options; with options.NumExpression E &gt; 0
    /// it also carries the model's first E expression directions as morph targets
    /// ("expression_&lt;e&gt;") and a weights track with each frame's values (AddFrames). The
    /// file appears only when Finish succeeds; disposing an unfinished writer leaves nothing
    /// at the path.</summary>
    public sealed class GlbWriter : IDisposable
    {
        readonly GlbWriterHandle handle;
        readonly int poseLength, numExpression;

        /// <summary>Starts the take at path of model (the writer keeps the model's data alive:
        /// the model may be disposed first). options null: the defaults; NumExpression above
        /// the model's count throws InvalidArgument.</summary>
        public GlbWriter(string path, Model model, GlbOptions options = null)
        {
            if (path == null) throw new ArgumentNullException("path");
            if (model == null) throw new ArgumentNullException("model");
            NativeGlbOptions o = GlbOptions.Of(options);
            Native.Check(Native.mvfit_glb_writer_new(out handle, Native.Utf8z(path), model.Handle, ref o));
            poseLength = model.PoseParamCount;
            numExpression = (int)o.num_expression.ToUInt64();
        }

        public void Dispose() { handle.Dispose(); }

        /// <summary>Appends frames at the neutral face: poses [frames][3J] and trans [frames][3]
        /// flattened. On an error nothing of the batch is added.</summary>
        public void Add(double[] poses, double[] trans)
        {
            int frames = GlbFrames.Count(poses, trans, poseLength);
            Native.Check(Native.mvfit_glb_writer_add(handle, poses, trans, new UIntPtr((uint)frames)));
        }

        /// <summary>Appends frames with their expression coefficients: expressions [frames][E]
        /// flattened, E = options.NumExpression (e.g. the first E of FitResult.Expression()),
        /// or null for the neutral face. Lengths are checked first (MvfitException Shape), then
        /// the library checks the values (NonFinite): on an error nothing of the batch is added.</summary>
        public void AddFrames(double[] poses, double[] trans, double[] expressions)
        {
            int frames = GlbFrames.Count(poses, trans, poseLength);
            if (expressions != null && expressions.Length != frames * numExpression)
                throw new MvfitException(ErrorCode.Shape, "expressions must hold [frames][" + numExpression + "] values (" +
                                         frames + " frames, GlbOptions.NumExpression " + numExpression + "), got " +
                                         expressions.Length);
            double[] e = expressions == null || expressions.Length == 0 ? null : expressions;
            Native.Check(Native.mvfit_glb_writer_add_frames(handle, poses, trans, e, new UIntPtr((uint)frames)));
        }

        /// <summary>Writes the file (atomically) with the shape betas baked in (at most the
        /// model's; the rest 0; null for the mean shape). Needs a frame. Once it has succeeded
        /// every call throws InvalidArgument; after an I/O error the writer is spent (dispose it).</summary>
        public void Finish(double[] betas)
        {
            betas = betas ?? new double[0];
            Native.Check(Native.mvfit_glb_writer_finish(handle, betas.Length == 0 ? null : betas,
                                                        new UIntPtr((uint)betas.Length)));
        }
    }

    internal static partial class Native
    {
        [DllImport(Lib)] internal static extern int mvfit_glb_writer_new(out GlbWriterHandle w, byte[] path, ModelHandle model,
            ref NativeGlbOptions o);
        [DllImport(Lib)] internal static extern int mvfit_glb_writer_add(GlbWriterHandle w, double[] poses, double[] trans,
            UIntPtr numFrames);
        [DllImport(Lib)] internal static extern int mvfit_glb_writer_add_frames(GlbWriterHandle w, double[] poses,
            double[] trans, double[] expressions, UIntPtr numFrames);
        [DllImport(Lib)] internal static extern int mvfit_glb_writer_finish(GlbWriterHandle w, double[] betas, UIntPtr numBetas);
        [DllImport(Lib)] internal static extern void mvfit_glb_writer_free(IntPtr w);
        [DllImport(Lib)] internal static extern int mvfit_glb_scene_writer_new(out GlbSceneWriterHandle w, byte[] path,
            ModelHandle model, ref NativeGlbOptions o);
        [DllImport(Lib)] internal static extern int mvfit_glb_scene_writer_add(GlbSceneWriterHandle w, int personId,
            UIntPtr firstFrame, double[] poses, double[] trans, UIntPtr numFrames);
        [DllImport(Lib)] internal static extern int mvfit_glb_scene_writer_set_shape(GlbSceneWriterHandle w, int personId,
            double[] betas, UIntPtr numBetas);
        [DllImport(Lib)] internal static extern int mvfit_glb_scene_writer_finish(GlbSceneWriterHandle w);
        [DllImport(Lib)] internal static extern void mvfit_glb_scene_writer_free(IntPtr w);
        [DllImport(Lib)] internal static extern int mvfit_mesh_write(byte[] path, int format, double[] vertices, uint numVertices,
            int[] faces, uint numFaces);
        [DllImport(Lib)] internal static extern int mvfit_glb_options_init(ref NativeGlbOptions o, uint version);
        [DllImport(Lib)] internal static extern int mvfit_glb_write_model(byte[] path, ModelHandle model, double[] betas,
            UIntPtr numBetas, double[] poses, double[] trans, uint numFrames, ref NativeGlbOptions o);
    }
}

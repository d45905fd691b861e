// Mvfit.Keypoints.cs - reading 2D detections and choosing the person (mvfit/keypoints.h).
// Frames are [view][keypoint][x, y, confidence] flattened; missing = (0, 0, 0).
using System;
using System.Runtime.InteropServices;

namespace Mvfit
{
    internal sealed class KeypointSequenceHandle : MvfitHandle
    {
        public KeypointSequenceHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_keypoint_sequence_free(handle); return true; }
    }

    /// <summary>mvfit_keypoint_format: the format of keypoint files.</summary>
    public enum KeypointFormat : int
    {
        /// <summary>By content: "people" -> OpenPose, "annots" -> EasyMocap,
        /// "instance_info" or a list of instances -> MMPose.</summary>
        Auto = 0,
        /// <summary>With a 137-keypoint layout (BODY_25_HANDS_FACE) the hand_left /
        /// hand_right / face arrays follow the body's.</summary>
        OpenPose = 1,
        EasyMocap = 2,
        /// <summary>MMPose / RTMPose predictions, one frame per file (keypoints
        /// [[x, y], ...] and keypoint_scores), e.g. COCO_WHOLEBODY_133, HALPE_136.</summary>
        MmPose = 3,
    }

    /// <summary>C struct mvfit_keypoint_read_options (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeKeypointReadOptions
    {
        public uint version;
        public int format;
        public uint num_keypoints;
        public uint reserved_;
        public IntPtr layout;
    }

    /// <summary>C struct mvfit_select_options (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeSelectOptions
    {
        public uint version;
        public int track;
        public double max_error_px;
        public int min_keypoints;
        public int max_seeds;
        public double track_px_per_m;
        public NativeTriangulateOptions triangulation;
    }

    /// <summary>Cross-view person selection options; a new instance holds the defaults.</summary>
    public sealed class SelectOptions
    {
        public bool Track;
        public double MaxErrorPx;
        public int MinKeypoints;
        public int MaxSeeds;
        public double TrackPxPerM;
        public TriangulateOptions Triangulation = new TriangulateOptions();

        public SelectOptions()
        {
            var o = new NativeSelectOptions();
            Native.Check(Native.mvfit_select_options_init(ref o, 1));
            Track = o.track != 0; MaxErrorPx = o.max_error_px; MinKeypoints = o.min_keypoints;
            MaxSeeds = o.max_seeds; TrackPxPerM = o.track_px_per_m;
        }

        internal NativeSelectOptions ToNative()
        {
            return new NativeSelectOptions
            {
                version = 1, track = Track ? 1 : 0, max_error_px = MaxErrorPx, min_keypoints = MinKeypoints,
                max_seeds = MaxSeeds, track_px_per_m = TrackPxPerM, triangulation = Triangulation.ToNative(),
            };
        }
    }

    /// <summary>Every frame of a set of camera folders (view i = folder i). Immutable.</summary>
    public sealed class KeypointSequence : IDisposable
    {
        readonly KeypointSequenceHandle handle;

        KeypointSequence(KeypointSequenceHandle h) { handle = h; }

        public void Dispose() { handle.Dispose(); }

        // Runs f with read options whose layout pointer stays valid during the call.
        static int WithOptions(Layout layout, KeypointFormat format, Func<NativeKeypointReadOptions, int> f)
        {
            var o = new NativeKeypointReadOptions();
            Native.Check(Native.mvfit_keypoint_read_options_init(ref o, 1));
            o.format = (int)format;
            bool added = false;
            try
            {
                if (layout != null)
                {
                    layout.Handle.DangerousAddRef(ref added);
                    o.layout = layout.Handle.DangerousGetHandle();
                }
                return f(o);
            }
            finally
            {
                if (added) layout.Handle.DangerousRelease();
            }
        }

        /// <summary>Reads the sub-folders of root holding .json files, sorted by name;
        /// layout (optional) fixes the keypoint count.</summary>
        public static KeypointSequence ReadRoot(string root, Layout layout = null)
        {
            return ReadRoot(root, KeypointFormat.Auto, layout);
        }

        /// <summary>ReadRoot for files of the given format.</summary>
        public static KeypointSequence ReadRoot(string root, KeypointFormat format, Layout layout = null)
        {
            KeypointSequenceHandle h = null;
            byte[] r = Native.Utf8z(root);
            Native.Check(WithOptions(layout, format, o => Native.mvfit_keypoint_sequence_read_root(out h, r, ref o)));
            return new KeypointSequence(h);
        }

        /// <summary>Reads the given camera folders (view i = cameraDirs[i]).</summary>
        public static KeypointSequence Read(string[] cameraDirs, Layout layout = null)
        {
            return Read(cameraDirs, KeypointFormat.Auto, layout);
        }

        /// <summary>Read for files of the given format.</summary>
        public static KeypointSequence Read(string[] cameraDirs, KeypointFormat format, Layout layout = null)
        {
            if (cameraDirs == null) throw new ArgumentNullException("cameraDirs");
            var ptrs = new IntPtr[cameraDirs.Length];
            try
            {
                for (int i = 0; i < ptrs.Length; i++)
                {
                    byte[] z = Native.Utf8z(cameraDirs[i]);
                    ptrs[i] = Marshal.AllocHGlobal(z.Length);
                    Marshal.Copy(z, 0, ptrs[i], z.Length);
                }
                KeypointSequenceHandle h = null;
                Native.Check(WithOptions(layout, format, o =>
                    Native.mvfit_keypoint_sequence_read(out h, ptrs, new UIntPtr((uint)ptrs.Length), ref o)));
                return new KeypointSequence(h);
            }
            finally
            {
                foreach (IntPtr p in ptrs) if (p != IntPtr.Zero) Marshal.FreeHGlobal(p);
            }
        }

        /// <summary>The people of one keypoint file (format detected): [person][keypoint][x, y, c] flattened.</summary>
        public static double[] ReadFile(string path, out int people, out int keypoints, Layout layout = null)
        {
            return ReadFile(path, KeypointFormat.Auto, out people, out keypoints, layout);
        }

        /// <summary>ReadFile for a file of the given format.</summary>
        public static double[] ReadFile(string path, KeypointFormat format, out int people, out int keypoints,
                                        Layout layout = null)
        {
            byte[] p = Native.Utf8z(path);
            uint np = 0, nk = 0;
            int rc = WithOptions(layout, format, o => Native.mvfit_keypoints_read_file(null, UIntPtr.Zero, out np, out nk, p, ref o));
            if (rc != (int)ErrorCode.BufferSize) Native.Check(rc);
            var buf = new double[3 * np * nk];
            Native.Check(WithOptions(layout, format, o =>
                Native.mvfit_keypoints_read_file(buf, new UIntPtr((uint)buf.Length), out np, out nk, p, ref o)));
            people = (int)np;
            keypoints = (int)nk;
            return buf;
        }

        public int NumViews
        {
            get { UIntPtr n; Native.Check(Native.mvfit_keypoint_sequence_num_views(out n, handle)); return (int)n.ToUInt64(); }
        }

        public int NumFrames
        {
            get { UIntPtr n; Native.Check(Native.mvfit_keypoint_sequence_num_frames(out n, handle)); return (int)n.ToUInt64(); }
        }

        public int NumKeypoints
        {
            get { uint n; Native.Check(Native.mvfit_keypoint_sequence_num_keypoints(out n, handle)); return (int)n; }
        }

        public string CameraName(int view)
        {
            IntPtr s;
            Native.Check(Native.mvfit_keypoint_sequence_camera_name(out s, handle, new UIntPtr((uint)view)));
            return Native.Utf8(s);
        }

        public long FrameNumber(int frame)
        {
            long n;
            Native.Check(Native.mvfit_keypoint_sequence_frame_number(out n, handle, new UIntPtr((uint)frame)));
            return n;
        }

        public int NumPeople(int frame, int view)
        {
            uint n;
            Native.Check(Native.mvfit_keypoint_sequence_num_people(out n, handle, new UIntPtr((uint)frame), new UIntPtr((uint)view)));
            return (int)n;
        }

        /// <summary>Frame `frame` taking person[v] in view v (-1 missing); null = person 0 everywhere.</summary>
        public double[] Frame(int frame, int[] person = null)
        {
            if (person != null && person.Length != NumViews) throw new ArgumentException("person needs one index per view");
            var o = new double[3 * NumViews * NumKeypoints];
            Native.Check(Native.mvfit_keypoint_sequence_frame(o, new UIntPtr((uint)o.Length), handle,
                                                              new UIntPtr((uint)frame), person));
            return o;
        }

        /// <summary>The cross-view consistent person of one frame.</summary>
        public double[] SelectFrame(int frame, Rig rig, out int[] person, out double errorPx, SelectOptions options = null)
        {
            var o = (options ?? new SelectOptions()).ToNative();
            var buf = new double[3 * NumViews * NumKeypoints];
            person = new int[NumViews];
            Native.Check(Native.mvfit_keypoint_sequence_select_frame(buf, new UIntPtr((uint)buf.Length), person, out errorPx,
                                                                     handle, new UIntPtr((uint)frame), rig.Handle, ref o));
            return buf;
        }

        /// <summary>The person in every frame: [frame][view] indices flattened; errorPx per frame.</summary>
        public int[] SelectAll(Rig rig, out double[] errorPx, SelectOptions options = null)
        {
            var o = (options ?? new SelectOptions()).ToNative();
            var person = new int[NumFrames * NumViews];
            errorPx = new double[NumFrames];
            Native.Check(Native.mvfit_keypoint_sequence_select_all(person, new UIntPtr((uint)person.Length), errorPx,
                                                                   handle, rig.Handle, ref o));
            return person;
        }
    }

    internal static partial class Native
    {
        [DllImport(Lib)] internal static extern int mvfit_keypoint_read_options_init(ref NativeKeypointReadOptions o, uint version);
        [DllImport(Lib)] internal static extern int mvfit_keypoints_read_file([Out] double[] o, UIntPtr capacity,
            out uint people, out uint keypoints, byte[] path, ref NativeKeypointReadOptions opts);
        [DllImport(Lib)] internal static extern int mvfit_keypoint_sequence_read(out KeypointSequenceHandle s, IntPtr[] dirs,
            UIntPtr count, ref NativeKeypointReadOptions opts);
        [DllImport(Lib)] internal static extern int mvfit_keypoint_sequence_read_root(out KeypointSequenceHandle s, byte[] root,
            ref NativeKeypointReadOptions opts);
        [DllImport(Lib)] internal static extern void mvfit_keypoint_sequence_free(IntPtr s);
        [DllImport(Lib)] internal static extern int mvfit_keypoint_sequence_num_views(out UIntPtr n, KeypointSequenceHandle s);
        [DllImport(Lib)] internal static extern int mvfit_keypoint_sequence_num_frames(out UIntPtr n, KeypointSequenceHandle s);
        [DllImport(Lib)] internal static extern int mvfit_keypoint_sequence_num_keypoints(out uint n, KeypointSequenceHandle s);
        [DllImport(Lib)] internal static extern int mvfit_keypoint_sequence_camera_name(out IntPtr name, KeypointSequenceHandle s, UIntPtr view);
        [DllImport(Lib)] internal static extern int mvfit_keypoint_sequence_frame_number(out long n, KeypointSequenceHandle s, UIntPtr frame);
        [DllImport(Lib)] internal static extern int mvfit_keypoint_sequence_num_people(out uint n, KeypointSequenceHandle s,
            UIntPtr frame, UIntPtr view);
        [DllImport(Lib)] internal static extern int mvfit_keypoint_sequence_frame([Out] double[] o, UIntPtr capacity,
            KeypointSequenceHandle s, UIntPtr frame, int[] person);
        [DllImport(Lib)] internal static extern int mvfit_select_options_init(ref NativeSelectOptions o, uint version);
        [DllImport(Lib)] internal static extern int mvfit_keypoint_sequence_select_frame([Out] double[] o, UIntPtr capacity,
            [Out] int[] person, out double errorPx, KeypointSequenceHandle s, UIntPtr frame, RigHandle rig,
            ref NativeSelectOptions opts);
        [DllImport(Lib)] internal static extern int mvfit_keypoint_sequence_select_all([Out] int[] person, UIntPtr capacity,
            [Out] double[] errorPx, KeypointSequenceHandle s, RigHandle rig, ref NativeSelectOptions opts);
    }
}
